// --traces K with --samples N: the first K sampled runs (sampling.hpp).
#include "projection/sampling.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;
using support::weight_from;

std::vector<Trace> sampled_runs(Stepper& st, const std::vector<Start>& starts, const Limits& lim, size_t k,
                                uint64_t seed, std::string& error, support::Loc& error_loc) {
  std::vector<Trace> out;
  double total = 0;
  Rational qtotal = 0;
  for (auto& s : starts) total += s.w.to_double(), qtotal += weight_from<Rational>(s.w);
  if (starts.empty()) return out;
  try {
    for (uint64_t i = 0; i < k; ++i) {
      std::mt19937_64 g(mix_seed(seed, i));
      // The same draws as a sample of project_sampled: the initial situation,
      // then one number per two-way step.
      double r = uniform01(g) * total;
      size_t si = 0;
      while (si + 1 < starts.size() && r >= starts[si].w.to_double()) r -= starts[si++].w.to_double();
      Trace t;
      t.start_index = si;
      Rational q = weight_from<Rational>(starts[si].w) / qtotal;
      Config c = starts[si].c;
      uint64_t steps = 0, same_time = 0;
      for (;;) {
        Resolution res = st.resolve(c);
        if (res.kind == Resolution::Final || res.kind == Resolution::Blocked) {
          t.status = res.kind == Resolution::Final ? "final" : "blocked";
          t.end = res.at.s;
          break;
        }
        if (res.kind == Resolution::Jump) {
          if (lim.horizon && *lim.horizon < res.time) {
            t.status = "cut";
            t.end = res.at.s;
            break;
          }
          t.steps.push_back(TraceStep{res.time, ast::compound(ast::names().tupdate, {ast::number(res.time)})});
          c = res.at;
          same_time = 0;
          continue;
        }
        if (lim.max_steps && steps >= *lim.max_steps) {
          t.status = "cut";
          t.end = res.at.s;
          break;
        }
        if (++same_time > 10000000) {
          std::string what = "the program";
          support::Loc l = describe_loop(res.at.prog, what);
          throw RuntimeError{l, "no progress: " + what + " takes more than 10000000 steps without time passing"};
        }
        ++steps;
        int pick = res.n - 1;
        if (res.n == 2) pick = uniform01(g) < res.ch[0].p.to_double() ? 0 : 1;
        q *= weight_from<Rational>(res.ch[pick].p);
        if (res.ch[pick].action) t.steps.push_back(TraceStep{res.at.s->start, res.ch[pick].action});
        c = res.ch[pick].c;
      }
      t.p = static_cast<double>(q);
      t.exact = support::exact_text(q);
      out.push_back(std::move(t));
    }
  } catch (const RuntimeError& e) {
    error = e.message;
    error_loc = e.loc;
  }
  return out;
}

}  // namespace pg::projection

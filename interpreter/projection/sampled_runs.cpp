// --traces K with --samples N: the first K sampled runs (sampling.hpp).
#include "projection/run_walker.hpp"
#include "projection/sampling.hpp"

namespace pg::projection {

using support::Rational;
using support::weight_from;

std::vector<Trace> sampled_runs(Stepper& st, const std::vector<Start>& starts, const Limits& lim, size_t k,
                                uint64_t seed, std::string& error, support::Loc& error_loc) {
  std::vector<Trace> out;
  double total = 0;
  Rational qtotal = 0;
  for (auto& s : starts) total += s.w.to_double(), qtotal += weight_from<Rational>(s.w);
  if (starts.empty()) return out;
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
    RunWalker run(st, lim.horizon, lim.max_steps);
    run.limit_configs(lim.max_configs, "projection stopped");
    for (bool going = true; going;) {
      RunWalker::Move m = run.next(c, [&] { return uniform01(g); });
      const Resolution& res = m.res;
      switch (m.kind) {
        case RunWalker::Kind::Error:  // the first error ends the search
          error = res.error->message;
          error_loc = res.error->loc;
          return out;
        case RunWalker::Kind::Final:
        case RunWalker::Kind::Blocked:
          t.status = m.kind == RunWalker::Kind::Final ? "final" : "blocked";
          t.end = res.at.s;
          going = false;
          break;
        case RunWalker::Kind::CutHorizon:
        case RunWalker::Kind::CutSteps:
          t.status = "cut";
          t.end = res.at.s;
          going = false;
          break;
        case RunWalker::Kind::Jump:
          t.steps.push_back(TraceStep{res.time, ast::compound(ast::names().tupdate, {ast::number(res.time)})});
          c = res.at;
          break;
        case RunWalker::Kind::Step:
          q *= weight_from<Rational>(res.ch[m.pick].p);
          if (res.ch[m.pick].action) t.steps.push_back(TraceStep{res.at.s->start, res.ch[m.pick].action});
          c = res.ch[m.pick].c;
          break;
      }
    }
    t.p = static_cast<double>(q);
    t.exact = support::exact_text(q);
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace pg::projection

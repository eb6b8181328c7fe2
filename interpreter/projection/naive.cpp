// Naive enumeration of every run (--no-merge): the baseline exact
// projection is checked against; same results, exponential cost.
#include <chrono>
#include <unordered_map>
#include <vector>

#include "projection/ends.hpp"
#include "projection/exact.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;
using support::weight_from;
using detail::add_end;
using detail::add_note;
using detail::add_stuck;
using detail::EndIndex;
using detail::finish_stats;

template <class W>
Outcome<W> project_naive(Stepper& st, const std::vector<Start>& starts, const Limits& lim) {
  auto t0 = std::chrono::steady_clock::now();
  Outcome<W> out;
  EndIndex fidx, bidx, sidx;
  out.explained = lim.explain;
  std::unordered_map<uint32_t, size_t> nidx;
  struct Item {
    Config c;
    W w;
    uint64_t steps;
    semantics::InstantGuard guard;  // this run's configurations at its time point
  };
  std::vector<Item> stack;
  const semantics::InstantGuard guard0(lim.max_steps.has_value());
  for (size_t i = starts.size(); i-- > 0;) stack.push_back(Item{starts[i].c, weight_from<W>(starts[i].w), 0, guard0});
  try {
    while (!stack.empty()) {
      Item it = std::move(stack.back());
      stack.pop_back();
      ++out.stats.configurations;
      out.stats.peak_configurations = std::max<uint64_t>(out.stats.peak_configurations, stack.size() + 1);
      if (lim.max_configs && stack.size() + 1 > *lim.max_configs)
        throw RuntimeError{{}, "more than " + std::to_string(*lim.max_configs) +
                                   " configurations are live (--max-configs); projection stopped"};
      Resolution r = st.resolve(it.c);
      if (r.kind == Resolution::Error) throw std::move(*r.error);
      for (uint32_t note : r.notes) add_note(out.notes, nidx, note, it.w);
      switch (r.kind) {
        case Resolution::Error:  // thrown above
          break;
        case Resolution::Final:
          out.final += it.w;
          add_end(out.finals, fidx, r.at, it.w);
          break;
        case Resolution::Blocked:
          out.blocked += it.w;
          add_end(out.blockeds, bidx, r.at, it.w);
          if (lim.explain) add_stuck(out.stuck_ends, sidx, r.at, it.w);
          break;
        case Resolution::Jump:
          ++out.stats.transitions;
          if (lim.horizon && *lim.horizon < r.time) {
            out.cut += it.w;
            if (lim.explain) out.cut_ends.push_back(EndConfig<W>{r.at, it.w, true, it.c.s->start});
          } else {
            stack.push_back(Item{r.at, it.w, it.steps, guard0});
          }
          break;
        case Resolution::Step:
          if (lim.max_steps && it.steps >= *lim.max_steps) {
            out.cut += it.w;
            if (lim.explain) out.cut_ends.push_back(EndConfig<W>{r.at, it.w, false, r.at.s->start});
            break;
          }
          for (int k = r.n; k-- > 0;) {
            ++out.stats.transitions;
            Item child{r.ch[k].c, it.w * weight_from<W>(r.ch[k].p), it.steps + 1, it.guard};
            if (auto err = child.guard.step(st.engine(), child.c.prog, child.c.s, child.c.aux, r.at.s->start)) throw std::move(*err);
            stack.push_back(std::move(child));
          }
          break;
      }
    }
  } catch (const RuntimeError& e) {
    out.error = true;
    out.error_loc = e.loc;
    out.error_message = e.message;
  }
  finish_stats(out.stats, t0);
  return out;
}

template Outcome<double> project_naive<double>(Stepper&, const std::vector<Start>&, const Limits&);
template Outcome<Rational> project_naive<Rational>(Stepper&, const std::vector<Start>&, const Limits&);

}  // namespace pg::projection

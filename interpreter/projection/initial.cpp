#include "projection/initial.hpp"

namespace pg::projection {

std::vector<std::pair<Num, State>> initial_situations(semantics::Engine& e) {
  auto states = e.initial_states();
  const auto& d = e.domain();
  for (auto& [prog, loc] : d.initial_beliefs) {
    PlainStepper st(e);
    std::vector<Start> starts;
    for (auto& [w, s] : states) starts.push_back(Start{w, Config{prog, s, nullptr, 0}});
    Limits lim;
    Outcome<support::Rational> o = project_exact<support::Rational>(st, starts, lim);
    if (o.error) throw semantics::RuntimeError{o.error_loc.known() ? o.error_loc : loc, "in initial_belief: " + o.error_message};
    if (o.final == 0) throw semantics::RuntimeError{loc, "initial_belief program has no final run: the prior is empty"};
    std::vector<std::pair<Num, State>> next;
    for (auto& f : o.finals) {
      State s0 = semantics::with_start(f.s, Num(0));
      support::Rational w = f.w / o.final;
      Num wn = support::to_num(w);
      bool merged = false;
      for (auto& x : next)
        if (x.second == s0) {
          x.first = x.first + wn;
          merged = true;
        }
      if (!merged) next.push_back({wn, s0});
    }
    states = std::move(next);
  }
  return states;
}

}  // namespace pg::projection

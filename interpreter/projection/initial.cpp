#include "projection/initial.hpp"

#include <unordered_map>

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
    std::unordered_map<State, size_t> index;
    for (auto& f : o.finals) {
      State s0 = semantics::with_start(f.s, Num(0));
      Num wn = support::num_of_weight(support::Rational(f.w / o.final));
      auto [it, fresh] = index.emplace(s0, next.size());
      if (fresh)
        next.push_back({wn, s0});
      else
        next[it->second].first = next[it->second].first + wn;
    }
    states = std::move(next);
  }
  return states;
}

}  // namespace pg::projection

#include "projection/initial.hpp"

#include <unordered_map>

namespace pg::projection {

InitialSituations initial_situations(semantics::Engine& e, std::optional<uint64_t> max) {
  InitialSituations out;
  auto failed = [&out](semantics::RuntimeError err) {
    out.error = std::move(err);
    return std::move(out);
  };
  std::vector<std::pair<Num, State>> states;
  try {
    states = e.initial_states(max);
  } catch (semantics::RuntimeError& err) {  // the engine's (--max-configs): a value from here up
    return failed(std::move(err));
  }
  const auto& d = e.domain();
  for (auto& [prog, loc] : d.initial_beliefs) {
    PlainStepper st(e);
    std::vector<Start> starts;
    for (auto& [w, s] : states) starts.push_back(Start{w, Config{prog, s, nullptr, 0}});
    Limits lim;
    lim.max_configs = max;
    Outcome<support::Rational> o = project_exact<support::Rational>(st, starts, lim);
    if (o.error) return failed({o.error_loc.known() ? o.error_loc : loc, "in initial_belief: " + o.error_message});
    if (o.final == 0) return failed({loc, "initial_belief program has no final run: the prior is empty"});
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
  out.situations = std::move(states);
  return out;
}

}  // namespace pg::projection

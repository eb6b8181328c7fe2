// The Engine: initial states from the initially clauses, enumerated or sampled.
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// ---------------------------------------------------------------- initial states

std::vector<std::pair<Num, State>> Engine::initial_states(std::optional<uint64_t> max) {
  std::vector<std::pair<Num, std::vector<std::pair<T, T>>>> acc{{Num(1), {}}};
  for (auto& in : d_.inits) {
    Num total(0);
    for (auto& [w, v] : in.dist) total = total + w;
    std::vector<std::pair<Num, std::vector<std::pair<T, T>>>> next;
    State s0 = make_state(d_, Num(0), {});
    T key = fluent_key(in.fluent, s0, nullptr);
    for (auto& [w, kv] : acc)
      for (auto& [wv, v] : in.dist) {
        if (wv.is_zero()) continue;
        auto kv2 = kv;
        kv2.push_back({key, value_at(v, s0, nullptr)});
        next.push_back({w * (wv / total), std::move(kv2)});
        if (max && next.size() > *max)  // counted while enumerating, before memory runs out
          throw RuntimeError{in.loc, "more than " + std::to_string(*max) +
                                         " initial situations (the combinations of the initially priors, up to "
                                         "this one; the limit is --max-configs)"};
      }
    acc = std::move(next);
  }
  // Merge equal states (e.g. two clauses for one fluent), keep first-seen order.
  std::vector<std::pair<Num, State>> out;
  std::unordered_map<State, size_t> index;
  for (auto& [w, kv] : acc) {
    State s = make_state(d_, Num(0), kv);
    auto [it, fresh] = index.emplace(s, out.size());
    if (fresh)
      out.push_back({w, s});
    else
      out[it->second].first = out[it->second].first + w;
  }
  return out;
}


State Engine::sample_initial_state(const std::function<double()>& u01) {
  State s0 = make_state(d_, Num(0), {});
  std::vector<std::pair<T, T>> kv;
  for (auto& in : d_.inits) {
    double total = 0;
    for (auto& [w, v] : in.dist) total += w.to_double();
    double r = u01() * total;
    T pick = in.dist.back().second;
    for (auto& [w, v] : in.dist) {
      if (w.is_zero()) continue;
      if (r < w.to_double()) {
        pick = v;
        break;
      }
      r -= w.to_double();
    }
    kv.push_back({fluent_key(in.fluent, s0, nullptr), value_at(pick, s0, nullptr)});
  }
  return make_state(d_, Num(0), kv);
}

}  // namespace pg::semantics

// Decision-theoretic choice in belief space (LANGUAGE.md §8): the value of a
// solve's rest from a controller belief is a closed-loop projection of it
// from every configuration of the belief, and a choice point takes the option
// of greatest value (finite-horizon expectimax over beliefs). Decisions and
// values are memoised on (belief, program, time); the horizon end is part of
// the program ('$solving'(P, HorizonEnd, U)).
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "belief/belief.hpp"
#include "projection/exact.hpp"

namespace pg::projection {

// How the solver runs (set by the drivers from --max-configs; the memo switch
// is for benchmarks: PGOLOG_SOLVE_NO_MEMO=1).
struct SolveOptions {
  uint64_t max_nodes = 1000000;  // decision nodes evaluated before giving up
  std::optional<uint64_t> max_configs;  // for each projection of a value
  bool memo = true;
  // Called about every two seconds while solving: decision nodes, memo hits, seconds.
  std::function<void(uint64_t nodes, uint64_t hits, double seconds)> on_progress;
};

// The options of a driver's limits (--max-configs, when given, bounds decision
// nodes and configurations alike; its progress report) and of the
// environment (PGOLOG_SOLVE_NO_MEMO=1 turns the memo off).
SolveOptions solve_options(const Limits& lim);

// Notes a resolution carries to the driver (Resolution::notes): a decision
// taken (its id) or a solve begun (kEntryNote | the id of its value).
constexpr uint32_t kEntryNote = 0x80000000u;

// True when value a is better than b: greater, beyond the §7 tolerance in
// double mode (support::compare_doubles, so a tie goes to the earlier
// option); exact under --exact.
bool solve_better(double a, double b);
bool solve_better(const support::Rational& a, const support::Rational& b);

// A decision's or a value's id, or the runtime error that stopped its
// evaluation (then `id` is meaningless): the solver hands errors up as values
// through its recursion (decide -> value -> the closed stepper -> decide).
struct SolveId {
  uint32_t id = 0;
  std::optional<semantics::RuntimeError> error;
};

template <class W>
class Solver {
 public:
  using Belief = belief::Belief<W>;
  // A choice point reached with a belief at a time.
  struct Decision {
    Belief b = nullptr;
    Num time;
    T at = nullptr;      // the solve's program before the choice
    T choice = nullptr;  // the choice point
    std::vector<T> labels;
    std::vector<uint32_t> values;  // the value node of each option
    size_t best = 0;
    bool busy = false;  // being evaluated (a choice point that returns to itself)
  };
  // The value of a controller program (a solve) from a belief at a time.
  struct Value {
    Belief b = nullptr;
    Num time;
    T prog = nullptr;
    W value{};
    std::vector<std::pair<uint32_t, W>> next;  // the first decisions reached, with their probabilities
  };

  // `st` is the closed-loop stepper whose choices this solver decides.
  Solver(semantics::Engine& e, Stepper& st, const SolveOptions& opt) : e_(e), st_(st), opt_(opt) {}

  // Decides the controller's Choice turn `t` with belief b at time `now`;
  // returns the decision's id, or the error (too many decision nodes, a
  // choice point that returns to itself, an option's error).
  SolveId decide(Belief b, const Num& now, const semantics::Turn& t);
  // The value of running `prog` (solve(P, H, U) or '$solving'(P, End, U))
  // from belief b at time `now`; returns the value node's id, or the error of
  // its projection or of U's value.
  SolveId value(Belief b, const Num& now, T prog);

  // While a value is being projected, its runs stop at their first choice
  // point (the stepper ends them as final, with the end marker as aux, and
  // notes the decision): the value is then sum over runs of their mass times
  // U at the end, or times the decision's value (expectimax).
  bool stopping() const { return stopping_; }
  const void* stop_marker() const { return &stopping_; }

  const Decision& decision(uint32_t id) const { return decisions_[id]; }
  // The value of decision `id` (of the option taken).
  const W& decision_value(uint32_t id) const { return values_[decisions_[id].values[decisions_[id].best]].value; }
  const Value& value_node(uint32_t id) const { return values_[id]; }
  uint64_t decision_nodes() const { return evaluations_; }
  uint64_t memo_hits() const { return hits_; }

 private:
  struct Key {
    const void* b;
    T prog;
    Num time;
    bool operator==(const Key& o) const { return b == o.b && prog == o.prog && time.identical(o.time); }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<const void*>()(k.b) * 31 + std::hash<const void*>()(k.prog) * 7 + k.time.hash();
    }
  };
  // Counts a decision node; the error past the bound.
  std::optional<semantics::RuntimeError> count_evaluation(T at);

  semantics::Engine& e_;
  Stepper& st_;
  SolveOptions opt_;
  std::vector<Decision> decisions_;
  std::vector<Value> values_;
  std::unordered_map<Key, uint32_t, KeyHash> decision_index_, value_index_;
  uint64_t evaluations_ = 0, hits_ = 0;
  bool stopping_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_report_ = t0_;
};

}  // namespace pg::projection

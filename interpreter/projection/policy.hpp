// The optimal policy of a plan with solve (pgolog policy, the REPL's
// solve(P, H, U)): the choice points it reaches under the optimal choices,
// each once per (belief, program, time), with the probability of reaching
// it, the watched beliefs, every option's value and the option taken, and
// the choice points that can come next.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "belief/belief.hpp"
#include "projection/exact.hpp"

namespace pg::projection {

struct PolicyEdge {
  size_t node = 0;  // index into Policy::nodes
  double p = 0;     // probability (from the start for roots, from the parent's choice for next)
  std::string exact;
};

struct PolicyOption {
  std::string label;  // ndet: the option; pickBest: the element
  double value = 0;
  std::string exact;
};

struct PolicyNode {
  double p = 0;  // probability that a run reaches this choice point
  std::string p_exact;
  Num time;
  std::vector<std::pair<std::string, double>> bel;  // the watched formulas (text as given)
  std::vector<std::string> bel_exact;
  std::string choice_point;  // the choice point's text
  support::Loc loc;
  std::vector<PolicyOption> options;
  size_t best = 0;
  std::vector<PolicyEdge> next;  // the choice points reached after taking the best option
};

struct Policy {
  std::optional<double> value;  // the policy's value (Report::policy_value)
  std::string value_exact;
  std::vector<PolicyEdge> roots;  // the first choice points
  std::vector<PolicyNode> nodes;  // in breadth-first order from the roots
  Stats stats;
  std::optional<semantics::RuntimeError> error;  // a mistake in the program (nothing else is meaningful then)
};

// Projects `starts` (closed loop, configurations withPol(World, Controller)
// with the controller's belief as aux) and collects the policy. Exact
// fractions when `exact`. An error is the policy's (Policy::error).
template <class W>
Policy build_policy(semantics::Engine& e, belief::Updater<W>& u, const std::vector<Start>& starts, const Limits& lim,
                    const std::vector<std::pair<std::string, T>>& watch, bool exact);

}  // namespace pg::projection

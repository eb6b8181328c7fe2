// The initial situations of a domain: every combination of the `initially`
// priors, conditioned and transformed by `initial_belief(P)` if present.
#pragma once
#include <optional>
#include <vector>

#include "projection/exact.hpp"

namespace pg::projection {

// Weighted initial states (weights sum to 1), or the error when
// initial_belief(P) fails or leaves no final run, or when there are more than
// `max` of them (counted while they are enumerated: --max-configs).
struct InitialSituations {
  std::vector<std::pair<Num, State>> situations;
  std::optional<semantics::RuntimeError> error;  // then `situations` is empty
};
InitialSituations initial_situations(semantics::Engine& e, std::optional<uint64_t> max = std::nullopt);

}  // namespace pg::projection

// The initial situations of a domain: every combination of the `initially`
// priors, conditioned and transformed by `initial_belief(P)` if present.
#pragma once
#include <vector>

#include "projection/exact.hpp"

namespace pg::projection {

// Weighted initial states (weights sum to 1). Throws semantics::RuntimeError
// when initial_belief(P) fails or leaves no final run.
std::vector<std::pair<Num, State>> initial_situations(semantics::Engine& e);

}  // namespace pg::projection

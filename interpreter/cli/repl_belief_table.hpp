// The REPL's `belief.`: the belief state as a table, a row a configuration
// (heaviest first): its weight, the fluents (and registers) whose values
// differ between configurations, and its process model; then the values all
// configurations share. Under ':format json' one object with every
// configuration.
#pragma once
#include "belief/belief.hpp"
#include "domain/domain.hpp"
#include "support/num.hpp"

namespace pg::cli::repl {

// Prints the table of belief b at time `now` over domain d (weights as
// fractions too when `exact`; JSON when `json`).
template <class W>
void print_belief_table(const domain::Domain& d, belief::Belief<W> b, const support::Num& now, bool exact, bool json);

}  // namespace pg::cli::repl

// Classes of initial situations that can never meet: configurations whose
// states differ in a fluent that nothing can change never merge, so plain
// exact projection explores such classes one after the other, reporting and
// freeing each before the next (docs/architecture.md, "Exploration order").
#pragma once
#include <optional>
#include <unordered_set>
#include <vector>

#include "projection/report.hpp"

namespace pg::projection {

// The fluents (domain::sig of name/arity) that something can change: the
// left side of a `:=` effect of an action, the argument of setF, clipF or
// assignF, and reg/1 (send, reply). nullopt when one of them names its fluent
// only at run time (a variable): then every fluent may change.
std::optional<std::unordered_set<uint64_t>> changing_fluents(const domain::Domain& d);

// Groups the initial situations (indices into `init`) by the values of the
// fluents that never change. Each class lists its members in increasing
// order; classes are in the order of their first member. One class when
// every fluent may change.
std::vector<std::vector<size_t>> never_meeting_classes(const domain::Domain& d,
                                                       const std::vector<std::pair<Num, State>>& init);

// Plain exact projection (with merging) of `prog` from `init`, class by
// class: each class is projected in a generation of its own, its final
// configurations are summed into the queries, and its terms and states are
// freed before the next class starts. The first class's error is the
// report's (Report::error).
template <class W>
Report project_exact_by_class(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init,
                              const std::vector<std::vector<size_t>>& classes, T prog, const Limits& lim,
                              const std::vector<QuerySpec>& qs, bool exact);

}  // namespace pg::projection

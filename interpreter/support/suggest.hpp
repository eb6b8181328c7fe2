// "Did you mean ...?": the known name closest to a misspelt one, shared by
// every diagnostic about an unknown name (fluents, actions, procedures,
// processes, queries, parameters, --truth/--query/--watch names).
#pragma once
#include <string>
#include <vector>

namespace pg::support {

// The edit distance of `a` and `b`: insertions, deletions, substitutions and
// transpositions of two adjacent characters each count 1 (optimal string
// alignment distance).
size_t edit_distance(const std::string& a, const std::string& b);

// The name among `names` closest to `name`: at most 2 edits away, and at most
// half of `name`'s length (so 1-letter names get no suggestion and 2- and
// 3-letter names one edit). Ties go to the first in `names`; `name` itself
// is never suggested. "" when none is close enough.
std::string closest_name(const std::string& name, const std::vector<std::string>& names);

// " (did you mean 'x'?)" for the closest name, or "".
std::string did_you_mean(const std::string& name, const std::vector<std::string>& names);

}  // namespace pg::support

// How the REPL's belief table is laid out: columns, and process models cut
// short, but never two different programs to the same text.
#pragma once
#include <string>
#include <vector>

namespace pg::cli::repl {

// At most `max` characters (UTF-8 code points), with "…" when cut.
std::string compact(const std::string& s, size_t max = 60);

// The texts of `full` cut to `max` code points (with "…"), except that texts
// which would then look the same while being different are cut later: just
// past the first code point where each differs from the others of its group
// (plus a little context), so that different texts always read differently.
std::vector<std::string> distinct_cuts(const std::vector<std::string>& full, size_t max = 60);

// The lines of a table (rows of cells, the first row the header): two
// spaces before each column, every column but the last padded to its widest
// cell (in bytes), the last one not padded.
std::vector<std::string> table_lines(const std::vector<std::vector<std::string>>& rows);

}  // namespace pg::cli::repl

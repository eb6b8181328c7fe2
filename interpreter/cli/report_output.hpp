// Printing a projection report: text or one JSON object (CLI.md).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "projection/report.hpp"

namespace pg::cli {

// One JSON object, as CLI.md shows (exact fractions with --exact, full stats with --stats).
// `traces` (optional) is added under the key "traces".
void print_json(const projection::Report& r, bool exact, bool full_stats,
                const nlohmann::ordered_json* traces = nullptr);
// The human-readable report.
void print_text(const projection::Report& r, const std::string& file, size_t nstarts, bool exact, bool stats);

}  // namespace pg::cli

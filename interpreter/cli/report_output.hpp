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
// One query of a report as JSON (CLI.md: probability, expectation or distribution);
// `sampled` (a report of --samples): a query without an interval (its value
// undefined in every sampled run) has "interval": null.
nlohmann::ordered_json query_json(const projection::QueryResult& q, bool exact, bool sampled = false);
// A dist(E) value as JSON: a number, true/false, or the value's text.
nlohmann::ordered_json dist_value_json(const projection::DistValue& v);
// "0.3  (3/10)" under --exact (the fraction when it differs), else "0.3".
std::string with_exact(double v, const std::string& ex, bool exact);
// The rows of a dist(E) query's table: value, probability, a bar of '#'.
std::string dist_table(const projection::QueryResult& q, bool exact, const std::string& indent);
// The JSON object that print_json prints.
nlohmann::ordered_json report_json(const projection::Report& r, bool exact, bool full_stats,
                                   const nlohmann::ordered_json* traces = nullptr);
// The human-readable report.
void print_text(const projection::Report& r, const std::string& file, size_t nstarts, bool exact, bool stats);

}  // namespace pg::cli

// Printing --explain (CLI.md "Analysis"): text after the masses, and the
// "explain" object of the JSON report (its shape is in docs/cli.md).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "projection/explain.hpp"

namespace pg::cli {

nlohmann::ordered_json explain_json(const projection::Explanation& x, bool exact);
std::string explain_text(const projection::Explanation& x, bool exact);

}  // namespace pg::cli

// Printing what `pgolog project` computed: one projection (the report, its
// explanation and traces), or several side by side (--main A --main B: a
// column per plan; --sweep: a row per value), as text or JSON.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/project_one.hpp"

namespace pg::cli {

// One projection of a comparison: which plan, which swept value, the result.
struct ProjectCase {
  std::string main;
  std::optional<std::pair<std::string, std::string>> sweep;  // (parameter, value text)
  std::vector<std::pair<std::string, std::string>> params;   // every parameter's value in force
  ProjectResult result;
};

struct OutputOptions {
  std::string file;
  bool exact = false;
  bool stats = false;
  bool json = false;
  bool table = false;  // several plans or a sweep: one table
};

// Prints every case: the single report, or the table (JSON: an array).
void print_cases(const std::vector<ProjectCase>& cases, const OutputOptions& o);

}  // namespace pg::cli

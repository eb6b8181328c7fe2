// JSON forms of numbers, one for all of pgolog's JSON output (docs/cli.md):
// a finite double is a JSON number in the shortest form that reads back as
// the same double (1.46e-15 stays 1.46e-15); infinities are the strings
// "inf" and "-inf", an undefined value the string "nan" (JSON has no
// literal for them).
#pragma once
#include <nlohmann/json.hpp>

#include "support/num.hpp"

namespace pg::cli {

nlohmann::ordered_json json_number(double v);
// A number of a term: an integer that fits in 64 bits as a JSON integer,
// anything else as json_number(its double).
nlohmann::ordered_json json_number(const support::Num& n);

}  // namespace pg::cli

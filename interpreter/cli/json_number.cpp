#include "cli/json_number.hpp"

#include <cmath>

namespace pg::cli {

nlohmann::ordered_json json_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v == 0 ? 0.0 : v;  // no -0
}

nlohmann::ordered_json json_number(const support::Num& n) {
  if (auto i = n.as_int64()) return *i;
  return json_number(n.to_double());
}

}  // namespace pg::cli

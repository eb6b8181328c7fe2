#include "support/format.hpp"

#include <cmath>
#include <cstdio>

namespace pg::support {

std::string fmt_num(double v) {
  if (std::isnan(v)) return "nan";
  if (v == 0) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double json_round(double v) {
  if (!std::isfinite(v)) return v;
  if (std::fabs(v) >= 1e9) return v;
  double r = std::round(v * 1e10) / 1e10;
  return r == 0 ? 0.0 : r;  // no -0
}

}  // namespace pg::support

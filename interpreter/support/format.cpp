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

}  // namespace pg::support

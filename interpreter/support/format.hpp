// The one number formatter: how probabilities and values are printed.
#pragma once
#include <string>

namespace pg::support {

// Text output: 6 significant digits, no trailing zeros ("0.03", "0.958904", "20").
std::string fmt_num(double v);

}  // namespace pg::support

#include "cli/common.hpp"

namespace pg::cli {
int cmd_repl(const std::vector<std::string>&) { return usage_error("repl", "the REPL is being built (issue 4)"); }
}  // namespace pg::cli

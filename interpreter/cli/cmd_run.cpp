#include "cli/common.hpp"

namespace pg::cli {
int cmd_run(const std::vector<std::string>&) { return usage_error("run", "not built yet"); }
int cmd_repl(const std::vector<std::string>&) { return usage_error("repl", "not built yet"); }
}  // namespace pg::cli

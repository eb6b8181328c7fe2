#include "cli/memory_limit.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "support/format.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PGOLOG_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PGOLOG_ASAN 1
#endif
#endif

namespace pg::cli {

namespace {
uint64_t g_applied = 0;
}

std::optional<uint64_t> parse_size(const std::string& text) {
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.')) return std::nullopt;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  std::string unit(end);
  for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() >= 3 && unit.compare(unit.size() - 2, 2, "IB") == 0) unit.resize(unit.size() - 2);
  else if (unit.size() == 2 && unit.back() == 'B') unit.pop_back();
  double mult = 1;
  if (unit == "K") mult = 1024.0;
  else if (unit == "M") mult = 1024.0 * 1024;
  else if (unit == "G") mult = 1024.0 * 1024 * 1024;
  else if (unit == "T") mult = 1024.0 * 1024 * 1024 * 1024;
  else if (!unit.empty() && unit != "B") return std::nullopt;
  double bytes = v * mult;
  if (!std::isfinite(bytes) || bytes < 1 || bytes > 9.0e18) return std::nullopt;
  return static_cast<uint64_t>(bytes);
}

uint64_t default_memory_ceiling() {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<uint64_t>(pages) / 4 * 3 * static_cast<uint64_t>(page);
}

void apply_memory_ceiling(uint64_t bytes) {
#ifdef PGOLOG_ASAN
  (void)bytes;
#else
  if (bytes == 0) return;
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) != 0) return;
  rlim_t want = static_cast<rlim_t>(bytes + kReservedSlack);
  if (rl.rlim_max != RLIM_INFINITY && want > rl.rlim_max) want = rl.rlim_max;
  rl.rlim_cur = want;
  if (setrlimit(RLIMIT_AS, &rl) == 0) g_applied = bytes;
#endif
}

std::string memory_ceiling_text() {
  if (g_applied == 0) return "";
  double gib = static_cast<double>(g_applied) / (1024.0 * 1024 * 1024);
  if (gib >= 1) return support::fmt_num(std::round(gib * 10) / 10) + " GiB";
  return support::fmt_num(std::round(gib * 1024)) + " MiB";
}

}  // namespace pg::cli

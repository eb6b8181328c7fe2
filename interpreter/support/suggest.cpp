#include "support/suggest.hpp"

#include <algorithm>

namespace pg::support {

size_t edit_distance(const std::string& a, const std::string& b) {
  // Three rows: the one before the previous one is needed for transpositions.
  std::vector<size_t> pp(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], pp[j - 2] + 1);
    }
    std::swap(pp, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_name(const std::string& name, const std::vector<std::string>& names) {
  size_t limit = std::min<size_t>(2, name.size() / 2);
  std::string best;
  size_t best_d = limit + 1;
  for (auto& n : names) {
    if (n == name) continue;
    size_t d = edit_distance(name, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& names) {
  std::string near = closest_name(name, names);
  return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
}

}  // namespace pg::support

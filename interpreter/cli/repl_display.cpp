#include "cli/repl_display.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace pg::cli::repl {

namespace {

bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Byte offsets of the code points of s.
std::vector<size_t> code_points(const std::string& s) {
  std::vector<size_t> at;
  for (size_t i = 0; i < s.size(); ++i)
    if (!continuation(s[i])) at.push_back(i);
  return at;
}

// The first `n` code points of s, with "…" when that leaves some out.
std::string cut(const std::string& s, size_t n) {
  std::vector<size_t> at = code_points(s);
  if (at.size() <= n) return s;
  return s.substr(0, at[n]) + "…";
}

// Index (in code points) of the first code point where a and b differ.
size_t first_difference(const std::string& a, const std::string& b) {
  std::vector<size_t> pa = code_points(a), pb = code_points(b);
  size_t n = std::min(pa.size(), pb.size());
  for (size_t i = 0; i < n; ++i) {
    size_t ea = i + 1 < pa.size() ? pa[i + 1] : a.size();
    size_t eb = i + 1 < pb.size() ? pb[i + 1] : b.size();
    if (a.compare(pa[i], ea - pa[i], b, pb[i], eb - pb[i]) != 0) return i;
  }
  return n;
}

}  // namespace

std::string compact(const std::string& s, size_t max) {
  if (max == 0 || code_points(s).size() <= max) return s;
  return cut(s, max - 1);
}

std::vector<std::string> distinct_cuts(const std::vector<std::string>& full, size_t max) {
  std::vector<std::string> out;
  for (auto& s : full) out.push_back(compact(s, max));
  std::map<std::string, std::vector<size_t>> groups;
  for (size_t i = 0; i < out.size(); ++i) groups[out[i]].push_back(i);
  for (auto& [shown, rows] : groups) {
    // The longest prefix two different texts of the group share decides how
    // far all of them are shown; equal prefixes of that length and more are
    // then impossible for different texts, and the longer cut (more than
    // `max` code points) cannot equal a text of another group either.
    size_t need = 0;
    bool clash = false;
    for (size_t a = 0; a < rows.size(); ++a)
      for (size_t b = a + 1; b < rows.size(); ++b)
        if (full[rows[a]] != full[rows[b]]) {
          clash = true;
          need = std::max(need, first_difference(full[rows[a]], full[rows[b]]) + 1);
        }
    if (!clash) continue;
    size_t n = std::max(need + 8, max);
    for (size_t r : rows) out[r] = cut(full[r], n);
  }
  return out;
}

std::vector<std::string> table_lines(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (auto& r : rows)
    for (size_t c = 0; c + 1 < r.size(); ++c) {
      if (width.size() <= c) width.resize(c + 1, 0);
      width[c] = std::max(width[c], r[c].size());
    }
  std::vector<std::string> lines;
  for (auto& r : rows) {
    std::string line = " ";
    for (size_t c = 0; c < r.size(); ++c) {
      line += " ";
      line += c + 1 < r.size() ? fmt::format("{:<{}}", r[c], width[c]) : r[c];
      if (c + 1 < r.size()) line += " ";
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace pg::cli::repl

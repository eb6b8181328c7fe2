// The REPL's cut of long process models (cli/repl_display.hpp).
#include <catch2/catch.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli/repl_display.hpp"

using pg::cli::repl::compact;
using pg::cli::repl::distinct_cuts;

TEST_CASE("compact keeps 60 code points and cuts 61 to 59 plus an ellipsis", "[cli]") {
  std::string s60(60, 'a'), s61(61, 'a');
  CHECK(compact(s60) == s60);
  CHECK(compact(s61) == std::string(59, 'a') + "…");
  // Code points, not bytes: 60 two-byte letters stay whole.
  std::string u60;
  for (int i = 0; i < 60; ++i) u60 += "é";
  CHECK(compact(u60) == u60);
  CHECK(compact(u60 + "é") == u60.substr(0, 59 * 2) + "…");
}

TEST_CASE("distinct_cuts leaves texts that already differ as compact cuts them", "[cli]") {
  std::vector<std::string> in{std::string(70, 'a'), std::string(70, 'b'), "short"};
  auto out = distinct_cuts(in);
  CHECK(out[0] == compact(in[0]));
  CHECK(out[1] == compact(in[1]));
  CHECK(out[2] == "short");
}

TEST_CASE("distinct_cuts shows different texts with one 60-character cut past their difference", "[cli]") {
  std::string common(83, 'x');
  std::vector<std::string> in{common + "right)],kernelProc", common + "left)],kernelProc", common + "right)],kernelProc"};
  auto out = distinct_cuts(in);
  // The first difference is at code point 83: 83 + 1 + 8 = 92 code points are shown.
  CHECK(out[0] == common + "right)],k…");
  CHECK(out[1] == common + "left)],ke…");
  CHECK(out[0] == out[2]);  // equal texts stay equal
  CHECK(out[0] != out[1]);
}

TEST_CASE("distinct_cuts: a text that is a prefix of another, and three texts", "[cli]") {
  std::string common(100, 'y');
  std::vector<std::string> in{common, common + "z", common + "zz" + std::string(50, 'q'), common + "zw"};
  auto out = distinct_cuts(in);
  std::set<std::string> shown(out.begin(), out.end());
  CHECK(shown.size() == in.size());
  CHECK(out[0] == common);  // short enough to show whole at the group's cut
}

TEST_CASE("compact: max 0 keeps everything; a text of exactly max code points is whole", "[cli]") {
  std::string s(100, 'a');
  CHECK(compact(s, 0) == s);
  CHECK(compact("abcd", 4) == "abcd");
  CHECK(compact("abcde", 4) == "abc…");  // 3 code points and the ellipsis: 4 in all
}

TEST_CASE("table_lines pads every column but the last to its widest cell", "[cli]") {
  // Widths by hand: column 0 = max(6, 3, 3) = 6 ("weight"), column 1 = max(5, 4, 5) = 5
  // ("tiger"); each column is preceded by two spaces.
  std::vector<std::vector<std::string>> rows{
      {"weight", "tiger", "process model"}, {"0.5", "left", "kernelProc"}, {"0.5", "right", "[a,kernelProc]"}};
  std::vector<std::string> lines = pg::cli::repl::table_lines(rows);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "  weight  tiger  process model");
  CHECK(lines[1] == "  0.5     left   kernelProc");
  CHECK(lines[2] == "  0.5     right  [a,kernelProc]");
  // One column: nothing padded.
  CHECK(pg::cli::repl::table_lines({{"weight"}, {"1"}}) == std::vector<std::string>{"  weight", "  1"});
}

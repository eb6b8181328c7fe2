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

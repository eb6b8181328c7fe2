// The REPL's input reader (grammar/parser.hpp): InputScanner, fed line by
// line, must agree with input_complete on the text so far, in linear time.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>

#include "grammar/parser.hpp"

TEST_CASE("InputScanner agrees with input_complete, line by line", "[grammar]") {
  const char* texts[] = {"x is 0.\n", "prob(0.\n5, a).\n", "a. /* c\n */\n", "a. /* open\n", "p('a. b\n",
                         "f(a,\n b).\n", "a % x.\n", "a.\n b\n", "'it''s'.\n"};
  for (const char* t : texts) {
    pg::syntax::InputScanner s;
    std::string text(t), sofar;
    size_t i = 0;
    while (i < text.size()) {
      size_t nl = text.find('\n', i);
      std::string line = text.substr(i, nl - i + 1);
      i = nl + 1;
      s.add(line);
      sofar += line;
      CHECK(s.complete() == pg::syntax::input_complete(sofar));
    }
  }
  // 50,000 open lines: linear
  pg::syntax::InputScanner s;
  auto t0 = std::chrono::steady_clock::now();
  s.add("proc(p,\n");
  for (int k = 0; k < 50000; ++k) {
    s.add("[a,\n");
    REQUIRE_FALSE(s.complete());
  }
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(40));  // rescanning: 1.25e9 bytes
}

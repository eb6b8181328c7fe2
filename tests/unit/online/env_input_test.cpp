// The pure parts of the environment protocol's input: LineBuffer (linear
// splitting with a maximum line length) and parse_env_message; and the
// UTF-8 checks of support/utf8 and the REPL's InputScanner.
#include <catch2/catch.hpp>
#include <chrono>
#include <string>

#include "grammar/parser.hpp"
#include "online/env_message.hpp"
#include "online/line_buffer.hpp"
#include "support/utf8.hpp"

using pg::online::EnvMessage;
using pg::online::LineBuffer;

TEST_CASE("utf8: well-formed and ill-formed sequences", "[support]") {
  using pg::support::invalid_utf8_at;
  const size_t npos = std::string::npos;
  CHECK(invalid_utf8_at("plain") == npos);
  CHECK(invalid_utf8_at("\xc3\xa9t\xc3\xa9") == npos);            // été
  CHECK(invalid_utf8_at("\xf0\x9f\x98\x80") == npos);             // U+1F600
  CHECK(invalid_utf8_at("a\xe9t\xe9") == 1);                      // Latin-1 é
  CHECK(invalid_utf8_at("\xc0\xaf") == 0);                        // overlong '/'
  CHECK(invalid_utf8_at("\xed\xa0\x80") == 0);                    // a surrogate
  CHECK(invalid_utf8_at("\xf4\x90\x80\x80") == 0);                // above U+10FFFF
  CHECK(invalid_utf8_at("ab\xe2\x82") == 2);                      // cut short
  CHECK(invalid_utf8_at(std::string("a\0b", 3)) == 1);            // NUL
  CHECK(pg::support::quote_prefix("m\xff") == "m\\xFF");
  CHECK(pg::support::quote_prefix(std::string(100, 'x'), 10) == "xxxxxxxxxx...");
  CHECK(pg::support::quote_prefix("\xc3\xa9\xc3\xa9", 3) == "\xc3\xa9...");  // never half a character
}

TEST_CASE("LineBuffer: lines across chunks, the maximum, linear time", "[online]") {
  LineBuffer b(8);
  std::string l;
  b.append("ab", 2);
  CHECK(b.next(l) == LineBuffer::Got::None);
  b.append("c\nde\n\nf", 7);
  REQUIRE(b.next(l) == LineBuffer::Got::Line);
  CHECK(l == "abc");
  REQUIRE(b.next(l) == LineBuffer::Got::Line);
  CHECK(l == "de");
  REQUIRE(b.next(l) == LineBuffer::Got::Line);
  CHECK(l == "");
  CHECK(b.next(l) == LineBuffer::Got::None);
  REQUIRE(b.rest(l) == LineBuffer::Got::Line);
  CHECK(l == "f");
  CHECK(b.rest(l) == LineBuffer::Got::None);
  b.append("123456789", 9);  // 9 bytes, no newline yet: already too long
  CHECK(b.next(l) == LineBuffer::Got::TooLong);
  // 64 MB in 4 KB chunks, one line: rescanning the pending line on every
  // chunk would read 16384 * 32 MB = 512 GB (minutes); linear is 64 MB.
  LineBuffer big(size_t(1) << 27);
  std::string chunk(4096, 'x');
  auto t0 = std::chrono::steady_clock::now();
  bool none = true;
  for (int i = 0; i < 16384; ++i) {
    big.append(chunk.data(), chunk.size());
    none = none && big.next(l) == LineBuffer::Got::None;
  }
  CHECK(none);
  big.append("\n", 1);
  REQUIRE(big.next(l) == LineBuffer::Got::Line);
  CHECK(l.size() == 16384u * 4096u);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(40));
}

TEST_CASE("parse_env_message: kinds and refusals", "[online]") {
  CHECK(pg::online::parse_env_message("  \r").kind == EnvMessage::Kind::Blank);
  EnvMessage t = pg::online::parse_env_message("{\"type\":\"time\",\"t\":12.5}");
  REQUIRE(t.kind == EnvMessage::Kind::Time);
  CHECK(t.t == pg::support::Num(25) / pg::support::Num(2));
  CHECK(pg::online::parse_env_message("{\"type\":\"reply\",\"id\":\"inspect\",\"value\":\"ok\"}").kind ==
        EnvMessage::Kind::Reply);
  auto why = [](const std::string& line) { return pg::online::parse_env_message(line).why; };
  CHECK(why("{\"type\":\"time\",\"t\":18446744073709551615}").find("out of range") != std::string::npos);
  CHECK(why("{\"type\":\"time\",\"t\":9223372036854775807}").empty());  // INT64_MAX is fine
  CHECK(why("{\"type\":\"time\",\"t\":-9223372036854775809}").find("out of range") != std::string::npos);
  CHECK(why("{\"type\":\"time\",\"t\":1e400}") == "a number is out of range");
  CHECK(why("{\"type\":\"reply\",\"id\":\"\xff\",\"value\":1}") == "not valid UTF-8 (byte 0xFF at column 23)");
  CHECK(why("{\"type\":\"reply\",\"id\":\"12345678901234567890123\",\"value\":1}").empty());  // digits in a string
  CHECK(why("[1]") == "expected an object with a \"type\"");
  CHECK(why("{\"type\":\"x\xc3\xa9\"}") == "unknown message type \"x\xc3\xa9\" (expected \"reply\" or \"time\")");
}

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

// support/utf8: the UTF-8 check every input goes through (files, the
// command line, env lines, the REPL) and the short quoting of bad text.
// Byte values are from the UTF-8 definition (RFC 3629).
#include <catch2/catch.hpp>

#include <string>

#include "support/utf8.hpp"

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

// parse_env_message (online/env_message.hpp): one line from `pgolog run
// --env`. Expected kinds, terms and messages are written out by hand from
// docs/cli.md ("External environment"); columns are counted in the comments.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include "ast/term.hpp"
#include "online/env_message.hpp"

using pg::online::EnvMessage;
using pg::online::parse_env_message;
using Kind = EnvMessage::Kind;
using pg::support::Num;

namespace {

std::string why(const std::string& line) {
  EnvMessage m = parse_env_message(line);
  CHECK(m.kind == Kind::Bad);
  return m.why;
}

// reply(Id, Value) as the parser must build it.
pg::ast::T reply(pg::ast::T id, pg::ast::T value) { return pg::ast::compound("reply", {id, value}); }
pg::ast::T atom(const char* s) { return pg::ast::atom(std::string(s)); }

}  // namespace

TEST_CASE("env message: blank lines", "[online]") {
  CHECK(parse_env_message("").kind == Kind::Blank);
  CHECK(parse_env_message("   ").kind == Kind::Blank);
  CHECK(parse_env_message(" \t\r").kind == Kind::Blank);  // a CRLF line's leftover "\r"
}

TEST_CASE("env message: valid time messages, exact values", "[online]") {
  EnvMessage m = parse_env_message("{\"type\":\"time\",\"t\":12.5}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t.exact());
  CHECK(m.t == Num(25) / Num(2));
  // 0.1 is the decimal 1/10, not the double nearest to it
  m = parse_env_message("{\"type\":\"time\",\"t\":0.1}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t.exact());
  CHECK(m.t == Num(1) / Num(10));
  m = parse_env_message("{\"type\":\"time\",\"t\":1e3}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t.exact());
  CHECK(m.t == Num(1000));
  // negative numbers are exact too: -0.5 = -1/2
  m = parse_env_message("{\"type\":\"time\",\"t\":-0.5}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t.exact());
  CHECK(m.t == Num(-1) / Num(2));
  // spaces around tokens and the key order do not matter
  m = parse_env_message(" { \"t\" : 40 , \"type\" : \"time\" } ");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t == Num(40));
}

TEST_CASE("env message: valid replies map JSON values to terms", "[online]") {
  EnvMessage m = parse_env_message("{\"type\":\"reply\",\"id\":\"inspect\",\"value\":\"ok\"}");
  REQUIRE(m.kind == Kind::Reply);
  CHECK(m.reply == reply(atom("inspect"), atom("ok")));
  // null -> nil, true/false -> the atoms, numbers -> numbers (docs/cli.md)
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"fork\",\"value\":null}").reply == reply(atom("fork"), atom("nil")));
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"a\",\"value\":true}").reply == reply(atom("a"), atom("true")));
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"a\",\"value\":false}").reply == reply(atom("a"), atom("false")));
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"a\",\"value\":3}").reply ==
        reply(atom("a"), pg::ast::number(Num(3))));
  m = parse_env_message("{\"type\":\"reply\",\"id\":\"a\",\"value\":-0.25}");
  REQUIRE(m.kind == Kind::Reply);
  REQUIRE(m.reply->arg(1)->is_num());
  CHECK(m.reply->arg(1)->num.exact());
  CHECK(m.reply->arg(1)->num == Num(-1) / Num(4));
  // a string of digits stays an atom (it is not a number)
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"12345678901234567890123\",\"value\":1}").reply ==
        reply(atom("12345678901234567890123"), pg::ast::number(Num(1))));
  // UTF-8 text, raw or as a JSON escape: \u00e9 is U+00E9, C3 A9 in UTF-8
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"x\",\"value\":\"\xc3\xa9t\xc3\xa9\"}").reply ==
        reply(atom("x"), atom("\xc3\xa9t\xc3\xa9")));
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"x\",\"value\":\"\\u00e9t\\u00e9\"}").reply ==
        reply(atom("x"), atom("\xc3\xa9t\xc3\xa9")));
  // a surrogate pair escape: U+1F600 = F0 9F 98 80
  CHECK(parse_env_message("{\"type\":\"reply\",\"id\":\"x\",\"value\":\"\\ud83d\\ude00\"}").reply ==
        reply(atom("x"), atom("\xf0\x9f\x98\x80")));
}

TEST_CASE("env message: unknown fields are ignored", "[online]") {
  EnvMessage m = parse_env_message("{\"type\":\"time\",\"t\":2,\"seq\":7,\"note\":{\"a\":[1,2]}}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t == Num(2));
  m = parse_env_message("{\"type\":\"reply\",\"id\":\"inspect\",\"value\":\"ok\",\"t\":5}");
  REQUIRE(m.kind == Kind::Reply);
  CHECK(m.reply == reply(atom("inspect"), atom("ok")));
  // ... but what they hold must still be UTF-8 and in range (the whole line is checked)
  CHECK(why("{\"type\":\"time\",\"t\":2,\"seq\":99999999999999999999}") ==
        "the integer 99999999999999999999 is out of range (at most 9223372036854775807)");
}

TEST_CASE("env message: a key given twice is refused", "[online]") {
  // JSON leaves duplicate names to the reader (RFC 8259 4); taking the last
  // one silently would hide a broken environment.
  CHECK(why("{\"type\":\"time\",\"t\":5,\"t\":3}") == "the key \"t\" appears twice");
  CHECK(why("{\"type\":\"reply\",\"type\":\"time\",\"t\":1}") == "the key \"type\" appears twice");
  // the same key in different (nested, ignored) objects is fine
  EnvMessage m = parse_env_message("{\"type\":\"time\",\"t\":1,\"a\":{\"t\":2},\"b\":{\"t\":3}}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t == Num(1));
}

TEST_CASE("env message: not JSON, not an object, a wrong type", "[online]") {
  CHECK(why("hello") == "not valid JSON");
  CHECK(why("{\"type\":\"time\",\"t\":1") == "not valid JSON");         // unclosed
  CHECK(why("{\"type\":\"time\",\"t\":1} {}") == "not valid JSON");     // two values
  CHECK(why("{\"type\":\"time\",\"t\":1,}") == "not valid JSON");       // trailing comma
  CHECK(why("{'type':'time','t':1}") == "not valid JSON");               // single quotes
  CHECK(why("{\"type\":\"time\",\"t\":NaN}") == "not valid JSON");      // NaN and Infinity are not JSON
  CHECK(why("{\"type\":\"time\",\"t\":Infinity}") == "not valid JSON");
  CHECK(why("{\"type\":\"time\",\"t\":-Infinity}") == "not valid JSON");
  // a lone surrogate escape is no character: refused before it can reach JSON output
  CHECK(why("{\"type\":\"reply\",\"id\":\"x\",\"value\":\"\\ud800\"}") == "not valid JSON");
  CHECK(why("[1]") == "expected an object with a \"type\"");
  CHECK(why("\"time\"") == "expected an object with a \"type\"");
  CHECK(why("{\"t\":1}") == "expected an object with a \"type\"");
  CHECK(why("{\"type\":5}") == "expected an object with a \"type\"");
  // pgolog's own outgoing message, echoed back, is an unknown type
  CHECK(why("{\"type\":\"send\",\"id\":\"fork\",\"value\":\"inspect\",\"t\":0}") ==
        "unknown message type \"send\" (expected \"reply\" or \"time\")");
}

TEST_CASE("env message: missing and ill-typed fields", "[online]") {
  CHECK(why("{\"type\":\"time\"}") == "a time message needs a number \"t\"");
  CHECK(why("{\"type\":\"time\",\"t\":\"5\"}") == "a time message needs a number \"t\"");
  CHECK(why("{\"type\":\"time\",\"t\":null}") == "a time message needs a number \"t\"");
  CHECK(why("{\"type\":\"reply\",\"id\":\"x\"}") == "a reply message needs \"id\" and \"value\"");
  CHECK(why("{\"type\":\"reply\",\"value\":1}") == "a reply message needs \"id\" and \"value\"");
  CHECK(why("{\"type\":\"reply\",\"id\":\"x\",\"value\":[1]}") == "a value must be a string, number, boolean or null");
  CHECK(why("{\"type\":\"reply\",\"id\":{},\"value\":1}") == "a value must be a string, number, boolean or null");
}

TEST_CASE("env message: integers out of the 64-bit range are refused, never wrapped", "[online]") {
  // INT64_MAX = 2^63 - 1 = 9223372036854775807 and INT64_MIN = -2^63 are the limits.
  EnvMessage m = parse_env_message("{\"type\":\"time\",\"t\":9223372036854775807}");
  REQUIRE(m.kind == Kind::Time);
  CHECK(m.t.as_int64() == INT64_MAX);
  m = parse_env_message("{\"type\":\"reply\",\"id\":\"x\",\"value\":-9223372036854775808}");
  REQUIRE(m.kind == Kind::Reply);
  CHECK(m.reply->arg(1)->num.as_int64() == INT64_MIN);
  // 2^63 = 9223372036854775808 (fits uint64, not int64)
  CHECK(why("{\"type\":\"time\",\"t\":9223372036854775808}") ==
        "the integer 9223372036854775808 is out of range (at most 9223372036854775807)");
  // 2^64 - 1 = 18446744073709551615: once read as -1 ("time goes backwards")
  CHECK(why("{\"type\":\"time\",\"t\":18446744073709551615}") ==
        "the integer 18446744073709551615 is out of range (at most 9223372036854775807)");
  // 2^64 and beyond no longer fit uint64 (nlohmann would read them as doubles)
  CHECK(why("{\"type\":\"time\",\"t\":18446744073709551616}") ==
        "the integer 18446744073709551616 is out of range (at most 9223372036854775807)");
  CHECK(why("{\"type\":\"reply\",\"id\":\"x\",\"value\":-9223372036854775809}") ==
        "the integer -9223372036854775809 is out of range (at least -9223372036854775808)");
  // a 60-digit integer is quoted by its first 40 bytes
  CHECK(why("{\"type\":\"time\",\"t\":" + std::string(60, '9') + "}") ==
        "the integer " + std::string(40, '9') + "... is out of range (at most 9223372036854775807)");
}

TEST_CASE("env message: numbers must be finite", "[online]") {
  // beyond the largest double (about 1.8e308): nlohmann refuses to read them
  CHECK(why("{\"type\":\"time\",\"t\":1e400}") == "a number is out of range");
  CHECK(why("{\"type\":\"time\",\"t\":-1e400}") == "a number is out of range");
  CHECK(why("{\"type\":\"reply\",\"id\":\"x\",\"value\":2e308}") == "a number is out of range");
  // the largest finite doubles are fine: 1e308 is exactly 10^308
  EnvMessage m = parse_env_message("{\"type\":\"reply\",\"id\":\"x\",\"value\":1e308}");
  REQUIRE(m.kind == Kind::Reply);
  CHECK(m.reply->arg(1)->num.exact());
}

TEST_CASE("env message: ill-formed UTF-8 is located by byte and column", "[online]") {
  // {"type":"reply","id":" is 22 bytes, so the id's first byte is column 23
  CHECK(why("{\"type\":\"reply\",\"id\":\"\xff\",\"value\":1}") == "not valid UTF-8 (byte 0xFF at column 23)");
  // Latin-1 'caf\xe9': the E9 is at column 23 + 3 = 26
  CHECK(why("{\"type\":\"reply\",\"id\":\"caf\xe9\",\"value\":1}") == "not valid UTF-8 (byte 0xE9 at column 26)");
  // a sequence cut short by the closing quote: C3 then '"' at column 23
  CHECK(why("{\"type\":\"reply\",\"id\":\"\xc3\",\"value\":1}") == "not valid UTF-8 (byte 0xC3 at column 23)");
  // an overlong '/' (C0 AF) and an encoded surrogate (ED A0 80)
  CHECK(why("{\"type\":\"reply\",\"id\":\"\xc0\xaf\",\"value\":1}") == "not valid UTF-8 (byte 0xC0 at column 23)");
  CHECK(why("{\"type\":\"reply\",\"id\":\"\xed\xa0\x80\",\"value\":1}") == "not valid UTF-8 (byte 0xED at column 23)");
  // outside any string, before the JSON is read: column 1
  CHECK(why("\xff{}") == "not valid UTF-8 (byte 0xFF at column 1)");
  // a raw NUL byte is no text either: column 9 in "{\"type\":\0..."
  CHECK(why(std::string("{\"type\":\0\"time\"}", 16)) == "not valid UTF-8 (byte 0x00 at column 9)");
}

TEST_CASE("env message: deeply nested JSON does not overflow the stack", "[online]") {
  // 300,000 nested arrays (600 KB, under the 1 MiB line maximum)
  std::string deep = "{\"type\":\"reply\",\"id\":\"x\",\"value\":" + std::string(300000, '[') + std::string(300000, ']') + "}";
  CHECK(why(deep) == "a value must be a string, number, boolean or null");
}

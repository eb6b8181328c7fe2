// LineBuffer (online/line_buffer.hpp): the environment protocol's line
// splitting. The expected splits are written out by hand; the cost is
// measured by LineBuffer::work() (bytes examined), not by the clock.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "online/line_buffer.hpp"

using pg::online::LineBuffer;
using Got = LineBuffer::Got;

namespace {

// Every complete line the buffer holds now, in order.
std::vector<std::string> drain(LineBuffer& b) {
  std::vector<std::string> out;
  std::string l;
  while (b.next(l) == Got::Line) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("LineBuffer: lines split across chunks", "[online]") {
  LineBuffer b(8);
  std::string l;
  b.append("ab", 2);
  CHECK(b.next(l) == Got::None);
  CHECK(b.pending() == 2);
  b.append("c\nde\n\nf", 7);
  // "abc\nde\n\nf": three complete lines "abc", "de", "", and "f" pending.
  CHECK(drain(b) == std::vector<std::string>{"abc", "de", ""});
  CHECK(b.pending() == 1);
  REQUIRE(b.rest(l) == Got::Line);
  CHECK(l == "f");
  CHECK(b.pending() == 0);
  CHECK(b.rest(l) == Got::None);
}

TEST_CASE("LineBuffer: a carriage return stays, a final newline adds no empty line", "[online]") {
  LineBuffer b;
  std::string l;
  b.append("a\r\nb\n", 5);
  CHECK(drain(b) == std::vector<std::string>{"a\r", "b"});
  CHECK(b.rest(l) == Got::None);  // nothing after the last "\n"
}

TEST_CASE("LineBuffer: NUL bytes are ordinary bytes of a line", "[online]") {
  LineBuffer b;
  std::string l;
  b.append("a\0b\n\0\n", 6);
  auto lines = drain(b);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] == std::string("a\0b", 3));  // 3 bytes, not cut at the NUL
  CHECK(lines[1] == std::string(1, '\0'));
}

TEST_CASE("LineBuffer: the maximum line length, exactly", "[online]") {
  std::string l;
  SECTION("a line of exactly the maximum is accepted") {
    LineBuffer b(8);
    b.append("12345678\n", 9);
    REQUIRE(b.next(l) == Got::Line);
    CHECK(l == "12345678");
  }
  SECTION("one byte more, with its newline, is too long; the prefix stays inside the line") {
    LineBuffer b(8);
    b.append("123456789\nnext\n", 15);
    REQUIRE(b.next(l) == Got::TooLong);
    CHECK(l == "123456789");  // the whole (short) line, nothing of "next"
    CHECK(b.next(l) == Got::TooLong);  // the buffer is left as it was
  }
  SECTION("a pending line of the maximum waits; one byte more is too long before its newline") {
    LineBuffer b(8);
    b.append("12345678", 8);
    CHECK(b.next(l) == Got::None);
    b.append("9", 1);
    REQUIRE(b.next(l) == Got::TooLong);
    CHECK(l == "123456789");
  }
  SECTION("at the end of the stream too") {
    LineBuffer b(4);
    b.append("12345", 5);
    CHECK(b.rest(l) == Got::TooLong);
  }
  SECTION("the default maximum is 1 MiB; the message gets the first 256 bytes") {
    CHECK(pg::online::kMaxEnvLine == 1048576u);
    LineBuffer b;
    std::string big(pg::online::kMaxEnvLine, 'x');
    b.append(big.data(), big.size());
    CHECK(b.next(l) == Got::None);  // 1,048,576 bytes: still allowed
    b.append("y", 1);
    REQUIRE(b.next(l) == Got::TooLong);
    CHECK(l == std::string(256, 'x'));
  }
}

TEST_CASE("LineBuffer: linear work on one long line", "[online]") {
  // 64 MiB in 4 KiB chunks, one line, looked at after every chunk.
  // Rescanning the pending line each time would examine
  // 4096 * (1 + 2 + ... + 16384) = 4096 * 16384 * 16385 / 2 ~ 5.5e11 bytes;
  // scanning each byte once examines 64 MiB + 1 (the newline).
  const size_t chunks = 16384, size = 4096, total = chunks * size;
  LineBuffer b(size_t(1) << 27);
  std::string chunk(size, 'x'), l;
  bool none = true;
  for (size_t i = 0; i < chunks; ++i) {
    b.append(chunk.data(), chunk.size());
    none = none && b.next(l) == Got::None;
  }
  CHECK(none);
  b.append("\n", 1);
  REQUIRE(b.next(l) == Got::Line);
  CHECK(l.size() == total);
  CHECK(b.work() == total + 1);
}

TEST_CASE("LineBuffer: linear work on many short lines fed byte by byte", "[online]") {
  // 200,000 lines "abcdefghi\n" (10 bytes), appended one byte at a time and
  // drained after each byte. Searching examines each byte once (2e6);
  // dropping taken lines moves at most what it drops, so work <= 2 * 2e6.
  // Rescanning the pending line on every byte would examine 1 + 2 + ... + 10
  // = 55 bytes a line, 5.5 * 2e6, above that bound.
  const std::string line = "abcdefghi\n";
  const size_t n = 200000, total = n * line.size();
  LineBuffer b;
  std::string l;
  size_t got = 0;
  for (size_t i = 0; i < n; ++i)
    for (char c : line) {
      b.append(&c, 1);
      while (b.next(l) == Got::Line) {
        ++got;
        if (l != "abcdefghi") FAIL("wrong line: " << l);
      }
    }
  CHECK(got == n);
  CHECK(b.pending() == 0);
  CHECK(b.work() >= total);
  CHECK(b.work() <= 2 * total);
}

TEST_CASE("LineBuffer: a long pending line after many taken ones is not moved again and again", "[online]") {
  // 1000 lines of 1000 bytes (1,001,000 bytes with newlines), then a line of
  // 4 MiB in 1 KiB chunks. Each compaction moves at most the bytes it drops,
  // so all moves together are at most the 1,001,000 dropped bytes; work <=
  // 2 * (1,001,000 + 4 MiB + 1).
  LineBuffer b(size_t(1) << 23);
  std::string l, shortline(1000, 's');
  shortline += '\n';
  for (int i = 0; i < 1000; ++i) b.append(shortline.data(), shortline.size());
  CHECK(drain(b).size() == 1000);
  // Compacting on every append would move the pending line each time:
  // 1 KiB * (1 + ... + 4096) ~ 8.6e9 bytes.
  std::string chunk(1024, 'L');
  bool none = true;
  for (int i = 0; i < 4096; ++i) {
    b.append(chunk.data(), chunk.size());
    none = none && b.next(l) == Got::None;
  }
  CHECK(none);
  b.append("\n", 1);
  REQUIRE(b.next(l) == Got::Line);
  CHECK(l.size() == 4096u * 1024u);
  const size_t total = 1001000 + 4096 * 1024 + 1;
  CHECK(b.work() >= total);
  CHECK(b.work() <= 2 * total);
}

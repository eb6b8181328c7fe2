// libFuzzer target: the environment protocol's reader (pgolog run --env).
// The bytes arrive in chunks whose sizes the input's first byte chooses;
// LineBuffer must split them exactly as a reference split at '\n' does
// (lines over the maximum excepted), and every line goes through
// parse_env_message; what it reports must be well-formed UTF-8.
#include <string>
#include <vector>

#include "online/env_message.hpp"
#include "online/line_buffer.hpp"
#include "support/utf8.hpp"

namespace {

void require(bool c) {
  if (!c) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  size_t chunk = static_cast<size_t>(data[0] % 64) + 1;
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const size_t max_line = 512;  // small, so that TooLong is reached
  pg::online::LineBuffer buf(max_line);
  std::vector<std::string> got;
  bool too_long = false;
  std::string line;
  for (size_t i = 0; i < text.size() && !too_long; i += chunk) {
    buf.append(text.data() + i, std::min(chunk, text.size() - i));
    for (;;) {
      auto g = buf.next(line);
      if (g == pg::online::LineBuffer::Got::None) break;
      if (g == pg::online::LineBuffer::Got::TooLong) {
        too_long = true;
        break;
      }
      got.push_back(line);
    }
  }
  if (!too_long) {
    auto g = buf.rest(line);
    if (g == pg::online::LineBuffer::Got::Line) got.push_back(line);
    too_long = g == pg::online::LineBuffer::Got::TooLong;
  }
  // Reference: split at '\n', the last piece only when non-empty.
  std::vector<std::string> ref;
  size_t b = 0;
  for (size_t i = 0; i <= text.size(); ++i)
    if (i == text.size() || text[i] == '\n') {
      if (i < text.size() || i > b) ref.push_back(text.substr(b, i - b));
      b = i + 1;
    }
  if (!too_long) {
    require(got == ref);
  } else {
    require(got.size() <= ref.size());
    for (size_t i = 0; i < got.size(); ++i) require(got[i] == ref[i]);
  }
  for (auto& l : got) {
    pg::online::EnvMessage m = pg::online::parse_env_message(l);
    require(pg::support::invalid_utf8_at(m.why) == std::string::npos);
    require(pg::support::invalid_utf8_at(pg::support::quote_prefix(l)) == std::string::npos);
    require(pg::support::quote_prefix(l).size() <= 83);
  }
  return 0;
}

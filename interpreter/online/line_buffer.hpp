// Splitting a byte stream into lines, in time linear in its length, with a
// maximum line length (the environment protocol of `pgolog run --env`).
#pragma once
#include <cstddef>
#include <string>

namespace pg::online {

// The longest line (without its newline) accepted from an environment: 1 MiB.
inline constexpr size_t kMaxEnvLine = size_t(1) << 20;

class LineBuffer {
 public:
  enum class Got { Line, None, TooLong };
  explicit LineBuffer(size_t max_line = kMaxEnvLine) : max_(max_line) {}
  // Adds bytes read from the stream.
  void append(const char* p, size_t n);
  // Takes the next complete line (without "\n"; a trailing "\r" is kept) into
  // `line`. TooLong: the pending line already holds more than the maximum
  // (then `line` is its first 256 bytes, for the message); the buffer is left as it is.
  Got next(std::string& line);
  // At the end of the stream: the last line when it had no newline.
  Got rest(std::string& line);
  // Bytes held and not yet taken.
  size_t pending() const { return buf_.size() - start_; }
  // More than a maximum line is held: a reader should take lines before it
  // appends more (so that what is held stays bounded).
  bool full() const { return pending() > max_; }
  // Bytes examined so far: searched for a newline, or moved when taken lines
  // are dropped. Each byte is searched once, and a move never exceeds the
  // bytes it drops, so this stays at most twice the bytes appended (the unit
  // tests check that bound).
  size_t work() const { return work_; }

 private:
  void compact();
  std::string buf_;
  size_t start_ = 0;    // where the next line begins
  size_t scanned_ = 0;  // bytes from start_ known to hold no newline
  size_t max_;
  size_t work_ = 0;
};

}  // namespace pg::online

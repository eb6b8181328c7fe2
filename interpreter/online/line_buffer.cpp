#include "online/line_buffer.hpp"

#include <algorithm>
#include <cstring>

namespace pg::online {

namespace {

// How much of a too-long line next() hands back for the message.
constexpr size_t kQuotedPrefix = 256;

}  // namespace

void LineBuffer::append(const char* p, size_t n) {
  compact();
  buf_.append(p, n);
}

void LineBuffer::compact() {
  // Dropping taken lines costs the bytes kept; doing it only once they are
  // at least half of the buffer keeps the total linear.
  if (start_ > 0 && start_ >= buf_.size() / 2) {
    work_ += buf_.size() - start_;
    buf_.erase(0, start_);
    start_ = 0;
  }
}

LineBuffer::Got LineBuffer::next(std::string& line) {
  const char* b = buf_.data() + start_;
  size_t have = buf_.size() - start_;
  const void* nl = scanned_ < have ? std::memchr(b + scanned_, '\n', have - scanned_) : nullptr;
  if (!nl) {
    work_ += have - scanned_;
    scanned_ = have;
    if (have > max_) {
      line.assign(b, std::min(kQuotedPrefix, have));
      return Got::TooLong;
    }
    return Got::None;
  }
  size_t len = static_cast<size_t>(static_cast<const char*>(nl) - b);
  work_ += len + 1 - scanned_;
  if (len > max_) {
    line.assign(b, std::min(kQuotedPrefix, len));
    return Got::TooLong;
  }
  line.assign(b, len);
  start_ += len + 1;
  scanned_ = 0;
  return Got::Line;
}

LineBuffer::Got LineBuffer::rest(std::string& line) {
  Got g = next(line);
  if (g != Got::None) return g;
  if (pending() == 0) return Got::None;
  line.assign(buf_, start_, std::string::npos);
  start_ = buf_.size();
  scanned_ = 0;
  return Got::Line;
}

}  // namespace pg::online

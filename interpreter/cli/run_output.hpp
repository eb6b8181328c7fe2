// Printing a run: the human trace or JSON Lines (one object per event).
#pragma once
#include <chrono>
#include <iostream>
#include <string>

#include "domain/domain.hpp"
#include "online/run.hpp"

namespace pg::cli {

class RunPrinter {
 public:
  RunPrinter(const domain::Domain& d, bool json, bool watch, std::ostream& out = std::cout)
      : d_(d), json_(json), watch_(watch), out_(out) {}
  void start(const std::string& main, const std::string& file, const std::string& world, uint64_t seed,
             semantics::State truth);
  void event(const online::Event& ev);
  // Whether every event is flushed at once (a run that waits: --env,
  // --realtime). Otherwise the output is flushed at the end event, before
  // anything is written to stderr (flush()), and at least every
  // kFlushInterval: a fast run then costs no write(2) per event, and a
  // reader still sees a long run's events as it goes.
  void set_flush_each(bool on) { flush_each_ = on; }
  void flush() { out_.flush(); last_flush_ = std::chrono::steady_clock::now(); }
  static constexpr std::chrono::milliseconds kFlushInterval{50};
  void set_flush_interval(std::chrono::milliseconds ms) { interval_ = ms; }  // for tests

 private:
  void done_event(bool end);
  const domain::Domain& d_;
  bool json_, watch_;
  std::ostream& out_;
  bool flush_each_ = false;
  std::chrono::milliseconds interval_ = kFlushInterval;
  std::string line_;  // an event's line, reused
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
};

}  // namespace pg::cli

// Printing a run: the human trace or JSON Lines (one object per event).
#pragma once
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

 private:
  const domain::Domain& d_;
  bool json_, watch_;
  std::ostream& out_;
};

}  // namespace pg::cli

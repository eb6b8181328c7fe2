// One projection of `pgolog project`: a plan of a loaded domain with its
// queries, in the mode the options select (exact, --exact, --samples, closed
// loop, --threads, --no-merge), with its traces. cmd_project runs one per
// plan (--main) and per swept value (--sweep).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "domain/domain.hpp"
#include "projection/exact.hpp"
#include "projection/report.hpp"

namespace pg::cli {

struct ProjectOptions {
  bool exact = false;
  bool no_merge = false;
  projection::Limits lim;
  std::optional<uint64_t> samples;
  uint64_t seed = 0;
  unsigned threads = 1;
  bool threads_given = false;
  std::optional<size_t> traces;  // --traces K
  bool progress = false;         // a sampling progress line on stderr
};

// A trace with its initial situation spelt out.
struct TraceOut {
  projection::Trace trace;
  std::vector<std::pair<std::string, std::string>> initial;  // (fluent, value), sorted by fluent
};

struct ProjectResult {
  projection::Report report;
  size_t nstarts = 0;  // initial situations (0: drawn from the priors)
  bool traced = false;          // --traces was given
  bool sampled_traces = false;  // traces are sampled runs (else the most probable)
  std::vector<TraceOut> traces;
  // The projection stopped at a mistake in the program: the CLI prints it
  // (nothing else is meaningful then).
  std::optional<semantics::RuntimeError> error;
};

// Projects `main` of `d`; a runtime error is the result's error.
ProjectResult project_one(const domain::Domain& d, const std::string& main,
                          const std::vector<projection::QuerySpec>& qs, const ProjectOptions& o);

// The fluent values of an initial state: every fluent an `initially` clause
// sets, and every other fluent whose value is not its default.
std::vector<std::pair<std::string, std::string>> initial_values(const domain::Domain& d, semantics::State s);

}  // namespace pg::cli

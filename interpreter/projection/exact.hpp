// Exact projection (the paper's doPr) by enumeration of configurations with
// merging of equal ones, time point by time point; and the naive trace
// enumeration (--no-merge) used as the baseline.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "projection/stepper.hpp"
#include "support/weight.hpp"

namespace pg::projection {

struct Stats {
  uint64_t configurations = 0;  // distinct configurations expanded
  uint64_t transitions = 0;     // STEP branches and clock jumps followed
  uint64_t merges = 0;          // configurations that joined an existing one
  uint64_t peak_configurations = 0;
  uint64_t peak_config_bytes = 0;  // bytes the exact driver held for them at that peak (states excluded)
  double seconds = 0;
  uint64_t peak_rss_kb = 0;
  uint64_t terms = 0;   // interned terms (programs, values) live at the end
  uint64_t collected = 0;    // terms and states freed by collections between time points
  uint64_t collections = 0;  // how many collections ran
  uint64_t states = 0;  // interned world states at the end
  uint64_t decision_nodes = 0;  // solve: decision nodes evaluated
  uint64_t memo_hits = 0;       // solve: decisions and values found in the memo
  uint64_t replayed = 0;        // roots answered by a whole-time-point summary (projection/summary.hpp; not printed)
  uint64_t carried = 0;         // time points that carried the last one's graph over (exact_carry.cpp; not printed)
  uint64_t carried_gone = 0;    // of those, how many took out the graph of roots that had gone (not printed)
};

template <class W>
struct EndMass {
  State s = nullptr;
  const void* aux = nullptr;
  W w{};
};

// A blocked or cut end configuration, kept for --explain.
template <class W>
struct EndConfig {
  Config at;
  W w{};
  bool horizon = false;  // cut by --horizon (else by --max-steps; blocked: unused)
  Num time;              // the clock when the run was cut
};

template <class W>
struct Outcome {
  W final{}, blocked{}, cut{};
  std::vector<EndMass<W>> finals;  // final configurations, merged by (state, aux), in order of first arrival
  std::vector<EndMass<W>> blockeds;
  // Only under Limits::explain: blocked configurations (merged) and cut ones.
  bool explained = false;
  std::vector<EndConfig<W>> stuck_ends, cut_ends;
  // The mass of the configurations that carried each note (Resolution::notes), in order of first arrival.
  std::vector<std::pair<uint32_t, W>> notes;
  Stats stats;
  bool error = false;
  support::Loc error_loc;
  std::string error_message;
};

struct Start {
  Num w;
  Config c;
};

class Collection;

// Exact projection with merging. With `shared`, the collection of a caller
// that projects several times in one scope (exact projection by class;
// the caller then reads the peak resident set: stats.peak_rss_kb stays 0);
// else one of its own.
template <class W>
Outcome<W> project_exact(Stepper& st, const std::vector<Start>& starts, const Limits& lim,
                         Collection* shared = nullptr);

// Naive enumeration of every run (no merging); same results, exponential cost.
template <class W>
Outcome<W> project_naive(Stepper& st, const std::vector<Start>& starts, const Limits& lim);

// One run, action by action, for --traces.
struct TraceStep {
  Num time;
  T action;  // ground action, or a tUpdate for a clock jump
};
struct Trace {
  double p = 0;
  std::string exact;  // exact probability text
  std::string status;  // final | blocked | cut
  size_t start_index = 0;  // which initial situation
  std::vector<TraceStep> steps;
  State end = nullptr;
};

// The k most probable runs (best-first search; probabilities only shrink along a run).
std::vector<Trace> most_probable_runs(Stepper& st, const std::vector<Start>& starts, const Limits& lim, size_t k,
                                      bool exact, std::string& error, support::Loc& error_loc);

uint64_t peak_rss_kb();

}  // namespace pg::projection

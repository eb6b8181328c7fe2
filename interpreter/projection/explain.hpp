// --explain: where the mass that is not final went (CLI.md "Analysis").
// Blocked runs: each distinct test that waits forever and each action whose
// Poss is false, with its location and the mass of the blocked runs waiting
// there; for a test on reg(Id), which process models could have replied and
// why they did not. Cut runs: where the program was when the run was cut.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "semantics/engine.hpp"
#include "projection/stepper.hpp"
#include "support/weight.hpp"

namespace pg::projection {

// What identifies one line of the explanation.
struct ExplainKey {
  std::string kind;  // blocked: "test" | "action" | "other"; cut: "horizon" | "max-steps"
  std::string what;  // the test or action (canonical text)
  support::Loc loc;  // where it was first written
  std::string time;  // cut: the clock when the run was cut ("" for blocked)
  bool operator<(const ExplainKey& o) const;
};
// For a waiting test on reg(Id): a process that could have replied, and why not.
struct WhyKey {
  std::string reg;      // Id
  std::string process;  // process name(s); "" when no process model replies to Id
  std::string status;   // "not running" | "never replies" | "no process replies"
  std::string detail;
  bool operator<(const WhyKey& o) const;
};

// The additive parts of an explanation (masses in W).
template <class W>
struct ExplainSums {
  std::map<ExplainKey, W> blocked, cut;
  std::map<std::pair<ExplainKey, WhyKey>, W> why;
  std::map<T, support::Loc> locs;  // where each leaf is written (a cache; not part of the sums)
  void add(const ExplainSums& o);
};

// Adds a blocked end configuration (prog, s) with weight w. The engine's
// belief must be set for a closed-loop configuration (bel in tests).
template <class W>
void explain_blocked(semantics::Engine& e, const Config& c, const W& w, ExplainSums<W>& out);
// Adds a cut end configuration; `horizon` tells --horizon from --max-steps,
// `time` is the clock when the run was cut.
template <class W>
void explain_cut(semantics::Engine& e, const Config& c, bool horizon, const Num& time, const W& w,
                 ExplainSums<W>& out);

// The explanation as numbers, ordered by mass (largest first), then location and text.
struct WhyReport {
  WhyKey key;
  double mass = 0;
  std::string exact;
};
struct ExplainEntry {
  ExplainKey key;
  double mass = 0;
  std::string exact;
  std::vector<WhyReport> why;
};
struct Explanation {
  std::vector<ExplainEntry> blocked, cut;
};
// Normalises by `total` (the mass of all runs); exact texts when `exact`.
template <class W>
Explanation explanation_of(const ExplainSums<W>& s, const W& total, bool exact);

}  // namespace pg::projection

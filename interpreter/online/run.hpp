// Online execution of a belief-based GOLOG_rp program (pgolog run, the REPL's
// run(P)): the controller executes the plan, keeps its belief state from its
// own actions, the clock and the world's replies, and answers bel/btest from
// it. The world is simulated (its process models executed with seeded random
// outcomes, world before controller at equal times) or an external process
// speaking JSON Lines (--env).
#pragma once
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "belief/belief.hpp"

namespace pg::online {

using ast::T;
using semantics::State;
using support::Num;

enum class Clock { Events, Tick, Realtime };

struct RunOptions {
  Clock clock = Clock::Events;
  Num tick = Num(1);
  uint64_t seed = 0;
  std::optional<Num> horizon;
  std::optional<uint64_t> max_steps;
  std::vector<std::pair<std::string, T>> watch;  // (text as given, formula)
  std::string env_command;                       // non-empty: external environment
  std::optional<double> env_timeout;             // --env-timeout S: seconds of silence that end the run
  size_t particles = 0;                          // > 0: particle belief (--particles N)
  std::optional<uint64_t> max_configs;           // bounds solve's decision nodes and configurations
  // run_sim frees the terms, states and beliefs the run no longer uses
  // once this many young ones exist (online/run_collection.hpp; then
  // whenever their number doubles); 0: never. `pgolog run` collects; the
  // REPL does not (it keeps using the updater and the terms after a run).
  // Tests set it small to collect at every time point.
  size_t collect_min = 0;
};

// One observable event of a run.
struct Event {
  Num t;
  std::string source;  // "controller", "world", "print", or "end"/"start"
  T action = nullptr;  // the ground action (print: the printed term)
  std::vector<std::pair<std::string, double>> bel;  // --watch values after the event
  std::vector<std::pair<std::string, std::string>> bel_exact;
  // choice events (solve, LANGUAGE.md §8): each option's label and value
  // from the controller's belief, and the option taken
  std::vector<std::pair<std::string, double>> options;
  std::vector<std::string> options_exact;
  std::string chosen;
  // end / start events
  std::string status;  // final | blocked | cut | error | interrupted
  std::string message; // error text
  State truth = nullptr;
};

using EventSink = std::function<void(const Event&)>;

template <class W>
struct RunResult {
  std::string status;  // final | blocked | cut | error | interrupted (SIGINT/SIGTERM)
  std::string message;
  support::Loc loc;
  State truth = nullptr;       // the world's final state (sim)
  belief::Belief<W> belief = nullptr;  // the controller's final belief
  Num t;
  uint64_t steps = 0;
};

// Runs `prog` (the controller) against a simulated world whose true
// configuration is (truth_state, truth_ll), with the controller's belief
// starting at b0. Events go to `sink` as they happen.
template <class W>
RunResult<W> run_sim(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b0, State truth_state,
                     T truth_ll, T prog, const RunOptions& opt, const EventSink& sink);

// Runs `prog` against an external environment (opt.env_command).
template <class W>
RunResult<W> run_env(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b0, State observed_state,
                     T prog, const RunOptions& opt, const EventSink& sink);

// Picks an entry of b by its weight with generator g (for the true world).
template <class W>
size_t draw_entry(belief::Belief<W> b, std::mt19937_64& g);

// The user-visible fluent values of a state, in declaration-independent
// canonical order: (name text, value term).
std::vector<std::pair<std::string, T>> visible_fluents(const domain::Domain& d, State s);

}  // namespace pg::online

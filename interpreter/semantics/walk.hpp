// The run walker: the one place where a configuration's silent steps are
// taken and where the one rule for runs that make no progress in time is
// applied (LANGUAGE.md §4: a configuration that recurs at one time point is an
// error naming the loop; under --max-steps runs are cut instead). Every driver
// (exact, naive, traces, sampling, closed loop, run with sim and env, belief
// advance and observe, the REPL) moves over turn() through walk() and checks
// its run's configurations at one time point with an InstantGuard.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semantics/engine.hpp"

namespace pg::semantics {

// A run that takes more than this many STEPs at one time point without a
// configuration recurring (a loop whose state keeps growing, such as a
// counter incremented for ever) is also a no-progress error unless
// --max-steps is given (then the run is cut at the user's bound).
inline constexpr uint64_t kMaxInstantSteps = 100000;
// Silent steps of one walk (programs that grow without recurring, such as a
// recursion that never reaches an action).
inline constexpr uint64_t kMaxSilentSteps = 1000000;

// Brent's cycle detection over a sequence of keys: O(1) memory, and a cycle
// of length λ entered after μ keys is found within μ + 2λ keys.
class CycleDetector {
 public:
  // Ids, not pointers: a collection during a run may free a remembered term
  // and reuse its memory, but ids are never reused.
  struct Key {
    uint64_t a = 0, b = 0, c = 0;
    bool operator==(const Key& o) const { return a == o.a && b == o.b && c == o.c; }
  };
  // False when `k` equals an earlier key of the sequence (a cycle).
  bool fresh(const Key& k) {
    ++count_;
    if (has_saved_ && k == saved_) return false;
    if (++lam_ == power_) {
      saved_ = k;
      has_saved_ = true;
      power_ <<= 1;
      lam_ = 0;
    }
    return true;
  }
  void reset() { *this = CycleDetector{}; }
  uint64_t count() const { return count_; }

 private:
  Key saved_;
  bool has_saved_ = false;
  uint64_t power_ = 1, lam_ = 0, count_ = 0;
};

// Why a run makes no progress.
enum class NoProgress {
  Recurs,        // a configuration recurs at one time point after STEPs
  RecursSilent,  // the program returns to itself through silent steps only
  TooManySteps,  // more than kMaxInstantSteps STEPs at one time point
  TooManySilent  // more than kMaxSilentSteps silent steps in one walk
};

// The no-progress error of LANGUAGE.md §4, located at the loop in `prog` (its
// first while loop or procedure call with a source location; a call of a
// procedure without one, at the procedure's definition).
RuntimeError no_progress(const Engine& e, NoProgress why, T prog, const Num& time);

// The result of a walk: the first turn that is not SILENT, the program it was
// taken on, and what the silent steps passed on the way.
struct Walk {
  Turn turn;                   // Done, Step, Wait or Choice
  T prog = nullptr;            // the program after the silent steps
  std::vector<T> printed;      // print(T) terms passed, in order
  std::vector<T> entered;      // solves begun: their running forms, in order
  std::optional<RuntimeError> error;  // a mistake in the program (turn is then meaningless)
};

// Takes prog's silent steps in s (the belief set in the engine is used by
// bel/btest and by the prints). Errors, including no progress among the
// silent steps, are returned as values.
Walk walk(Engine& e, T prog, State s);

// The configurations one run reaches at one time point: a recurrence, or too
// many STEPs without --max-steps, is the no-progress error.
class InstantGuard {
 public:
  explicit InstantGuard(bool max_steps_given) : cut_(max_steps_given) {}
  // Time has moved: a new time point begins.
  void new_instant() { seen_.reset(); }
  // The run is at (prog, s, aux) after a STEP at time `now`; an error when
  // the rule trips (never under --max-steps, which cuts instead).
  std::optional<RuntimeError> step(const Engine& e, T prog, State s, const void* aux, const Num& now);

 private:
  bool cut_;
  CycleDetector seen_;
};

}  // namespace pg::semantics

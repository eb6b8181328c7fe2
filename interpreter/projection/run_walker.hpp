// One run through a stepper, one branch at a time: the loop shared by
// sampling, --traces with --samples, and `run` (the simulated world and an
// environment). It resolves the configuration (semantics::walk, through the
// stepper), applies the one no-progress rule to the run's configurations at
// one time point (semantics::InstantGuard), cuts at --max-steps and at the
// horizon, draws the branch of a STEP, and stops a run whose configurations
// at one time point outgrow --max-configs (each weighed by the programs it
// runs concurrently, config_weight: docs/spec-notes.md S23 and S25).
#pragma once
#include <optional>
#include <string>

#include "projection/stepper.hpp"

namespace pg::projection {

class RunWalker {
 public:
  enum class Kind { Final, Blocked, Jump, Step, CutSteps, CutHorizon, Error };
  struct Move {
    Kind kind = Kind::Final;
    Resolution res;  // Error: res.error; Step: res.ch[pick] is the branch taken
    int pick = -1;
  };
  // horizon: a jump past it cuts the run (nullopt: the driver decides).
  RunWalker(Stepper& st, std::optional<Num> horizon, std::optional<uint64_t> max_steps)
      : st_(st), horizon_(std::move(horizon)), max_steps_(max_steps), guard_(max_steps.has_value()) {}

  // The next move of the run at c; u01() gives a uniform number in [0,1),
  // drawn once per two-way STEP. The caller moves the run (res.at after a
  // jump, res.ch[pick].c after a step) and calls time_moved() when the clock
  // moves without a jump (an environment's time message).
  template <class U01>
  Move next(const Config& c, U01&& u01) {
    Move m;
    m.res = st_.resolve(c);
    Resolution& r = m.res;
    switch (r.kind) {
      case Resolution::Error:
        m.kind = Kind::Error;
        return m;
      case Resolution::Final:
        m.kind = Kind::Final;
        return m;
      case Resolution::Blocked:
        m.kind = Kind::Blocked;
        return m;
      case Resolution::Jump:
        if (horizon_ && *horizon_ < r.time) {
          m.kind = Kind::CutHorizon;
          return m;
        }
        guard_.new_instant();
        instant_weight_ = 0;
        m.kind = Kind::Jump;
        return m;
      case Resolution::Step:
        break;
    }
    if (max_steps_ && steps_ >= *max_steps_) {
      m.kind = Kind::CutSteps;
      return m;
    }
    ++steps_;
    m.pick = r.n - 1;
    if (r.n == 2) m.pick = u01() < r.ch[0].p.to_double() ? 0 : 1;
    const Config& to = r.ch[m.pick].c;
    if (auto err = guard_.step(st_.engine(), to.prog, to.s, to.aux, r.at.s->start)) {
      r.error = std::move(err);
      m.kind = Kind::Error;
      return m;
    }
    if (max_configs_ && instant_weight_ == 0) instant_weight_ = config_weight(c.prog);  // the instant's first
    if (max_configs_ && (instant_weight_ += config_weight(to.prog)) > *max_configs_) {
      r.error = semantics::RuntimeError{{}, "more than " + std::to_string(*max_configs_) +
                                                " configurations are live (--max-configs); " + what_};
      m.kind = Kind::Error;
      return m;
    }
    m.kind = Kind::Step;
    return m;
  }
  // --max-configs: the configurations the run has passed through at its
  // current time point are live (the no-progress guard holds them, as exact
  // projection holds a time point's nodes), each weighed by config_weight;
  // past n, the step is an Error resolution whose message ends in `what`
  // ("projection stopped", "run stopped").
  void limit_configs(std::optional<uint64_t> n, std::string what) {
    max_configs_ = n;
    what_ = std::move(what);
  }
  void time_moved() {
    guard_.new_instant();
    instant_weight_ = 0;
  }
  uint64_t steps() const { return steps_; }

 private:
  Stepper& st_;
  std::optional<Num> horizon_;
  std::optional<uint64_t> max_steps_;
  semantics::InstantGuard guard_;
  uint64_t steps_ = 0;
  std::optional<uint64_t> max_configs_;
  uint64_t instant_weight_ = 0;  // --max-configs: the weight of this time point's configurations
  std::string what_;
};

}  // namespace pg::projection

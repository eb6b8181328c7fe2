// The REPL's history: the do/observe/time events the belief went through
// since it was last reset, a stack that :undo pops. It is replayed by :exact
// (in the other arithmetic), by :undo and after a domain change that keeps
// the belief.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "ast/term.hpp"
#include "belief/belief.hpp"
#include "support/num.hpp"

namespace pg::cli::repl {

// One event of the history.
struct Event {
  bool observe = false;   // a reply observation; else an ordinary action (tUpdate for time(T))
  ast::T g = nullptr;     // ground action
  support::Num t;         // when it happened
};

class History {
 public:
  void push(Event ev) { events_.push_back(std::move(ev)); }
  // Takes the last event off. Requires !empty().
  Event pop();
  void clear() { events_.clear(); }
  bool empty() const { return events_.empty(); }
  const std::vector<Event>& events() const { return events_; }
  // The clock after the events: the last event's time, or 0.
  support::Num time() const;

 private:
  std::vector<Event> events_;
};

// The command that made `ev`, as :undo names it: "do(A)", "observe(R)" or "time(T)".
std::string command_text(const Event& ev);

// The belief after the events of `h` from b0, or none when an observation
// has probability 0 on the way.
template <class W>
std::optional<belief::Belief<W>> replay_events(belief::Updater<W>& u, belief::Belief<W> b0, const History& h) {
  belief::Belief<W> b = b0;
  for (const Event& ev : h.events()) {
    if (ev.observe) {
      auto r = u.observe(b, ev.g, ev.t);
      if (!r) return std::nullopt;
      b = *r;
    } else {
      b = u.act(b, ev.g, ev.t);
    }
  }
  return b;
}

}  // namespace pg::cli::repl

#include "cli/repl_history.hpp"

#include "ast/printer.hpp"

namespace pg::cli::repl {

Event History::pop() {
  Event ev = events_.back();
  events_.pop_back();
  return ev;
}

support::Num History::time() const { return events_.empty() ? support::Num(0) : events_.back().t; }

std::string command_text(const Event& ev) {
  if (ev.observe) return "observe(" + ast::show(ev.g) + ")";
  if (ev.g->op == ast::Op::TUpdate) return "time(" + ast::show(ev.g->args()[0]) + ")";
  return "do(" + ast::show(ev.g) + ")";
}

}  // namespace pg::cli::repl

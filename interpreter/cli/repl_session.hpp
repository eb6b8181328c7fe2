// The REPL's session (pgolog repl): the model built from the loaded files and
// the clauses typed in, the belief state, the clock, the history and the
// watched formulas. Independent of the terminal (see repl_terminal.hpp): one
// complete input in, results on stdout, diagnostics on stderr. The commands
// are in repl_commands.hpp, the model in repl_model.hpp.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "belief/belief.hpp"
#include "cli/repl_history.hpp"
#include "cli/repl_model.hpp"
#include "cli/repl_output.hpp"
#include "cli/repl_watch.hpp"
#include "support/weight.hpp"

namespace pg::cli::repl {

// The part of a session an input may change; copied before each input and
// restored when the input fails.
struct SessionState {
  std::vector<Source> sources;
  std::shared_ptr<Model> model;
  History history;
  std::vector<Watch> watches;
  support::Num now;
  belief::Belief<double> bd = nullptr;
  belief::Belief<support::Rational> br = nullptr;
};

// What the commands work on: the state and the session's settings.
struct Context {
  SessionState st;
  Output out;
  bool interactive = false;  // on a terminal: long commands run under the fork guard
  bool exact = false;        // ':exact': weights are fractions
  // repl --set NAME=V: parameter values of every model the session builds
  // (Domain::param_overrides; a :reload keeps them).
  std::map<std::string, syntax::SynTerm> params;
  uint64_t seed = 0;         // ':seed'
  bool quit = false;         // ':quit' was given
};

// The current belief and its updater in weight type W (double, or Rational under :exact).
template <class W>
belief::Belief<W>& current(Context& cx) {
  if constexpr (std::is_same_v<W, double>)
    return cx.st.bd;
  else
    return cx.st.br;
}
template <class W>
belief::Updater<W>& updater(Context& cx) {
  if constexpr (std::is_same_v<W, double>)
    return *cx.st.model->ud;
  else
    return *cx.st.model->ur;
}
// The number of configurations of the current belief.
size_t belief_size(const Context& cx);

// Back to the model's initial belief at t=0, with an empty history.
void reset_belief(Context& cx);
// Recomputes the belief in the arithmetic `exact` from the model's initial
// belief and the history. False when the history does not replay.
bool replay(Context& cx, bool exact);
// Installs model m built with new clauses (`why`: how they change the model,
// empty when they do not): the belief is reset, or kept by replaying its
// history on m. Prints what happened when the belief had moved.
void install_model(Context& cx, std::shared_ptr<Model> m, const std::string& why);

class Session {
 public:
  // colour: diagnostics in colour; interactive: on a terminal (long commands
  // run in a child process so that Ctrl-C cancels them).
  Session(bool colour, bool interactive);

  // Loads the files given on the command line. False (diagnostics printed) on error.
  // `params`: repl --set's parameter values, for every model of the session.
  bool start(const std::vector<std::string>& files, const std::map<std::string, syntax::SynTerm>& params = {});
  // Handles one complete input (clauses ending with '.', or one meta command
  // line starting with ':'). Returns false when it reported an error.
  bool handle(const std::string& text);
  bool quit_requested() const { return cx_.quit; }
  // Names for tab completion: procedures, fluents, actions, built-ins, commands.
  std::vector<std::string> completion_names() const;
  std::string banner() const;

 private:
  // The clauses of input `id`: declarations (added together up to the next
  // command) and commands, in order.
  bool clauses(uint32_t id);

  Context cx_;
  int input_no_ = 0;
};

}  // namespace pg::cli::repl

// The REPL's session (pgolog repl): the domain built from the loaded files
// and the clauses typed in, the belief state, the clock, and the commands of
// CLI.md's REPL table. Independent of the terminal (see repl_terminal.hpp):
// one complete input in, results on stdout, diagnostics on stderr.
#pragma once
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "belief/belief.hpp"
#include "domain/domain.hpp"
#include "semantics/engine.hpp"
#include "support/diagnostics.hpp"
#include "support/weight.hpp"

namespace pg::cli::repl {

using json = nlohmann::ordered_json;

// Everything derived from the session's sources: rebuilt (never patched)
// whenever the domain changes, because Engine and Updater cache by pointer.
struct Model {
  std::unique_ptr<domain::Domain> d;
  std::unique_ptr<semantics::Engine> e;
  std::unique_ptr<belief::Updater<double>> ud;
  std::unique_ptr<belief::Updater<support::Rational>> ur;
  std::vector<std::pair<support::Num, semantics::State>> init;
  belief::Belief<double> b0d = nullptr;
  belief::Belief<support::Rational> b0r = nullptr;
};

// One source of clauses: a file (all its clauses) or an input typed in (the
// declaration clauses among its clauses, by index).
struct Source {
  uint32_t id = 0;    // in support::sources()
  std::string path;   // file path ("" for typed input)
  bool typed = false;
  std::vector<size_t> pick;  // typed: indices of the declaration clauses
};

// An event the belief went through since the last reset (replayed by :exact,
// after a domain change that keeps the belief, and by :undo).
struct Event {
  bool observe = false;  // a reply observation; else an ordinary action
  ast::T g = nullptr;    // ground action
  support::Num t;
};

// A formula of :watch: its text as typed and its canonical form.
struct Watch {
  std::string text;
  ast::T f = nullptr;
};

// The part of a session an input may change; copied before each input and
// restored when the input fails.
struct SessionState {
  std::vector<Source> sources;
  std::shared_ptr<Model> model;
  std::vector<Event> history;
  std::vector<Watch> watches;
  support::Num now;
  belief::Belief<double> bd = nullptr;
  belief::Belief<support::Rational> br = nullptr;
};

class Session {
 public:
  // colour: diagnostics in colour; interactive: on a terminal (long commands
  // run in a child process so that Ctrl-C cancels them).
  Session(bool colour, bool interactive) : colour_(colour), interactive_(interactive) {}

  // Loads the files given on the command line. False (diagnostics printed) on error.
  bool start(const std::vector<std::string>& files);
  // Handles one complete input (clauses ending with '.', or one meta command
  // line starting with ':'). Returns false when it reported an error.
  bool handle(const std::string& text);
  bool quit_requested() const { return quit_; }
  // Names for tab completion: procedures, fluents, actions, built-ins, commands.
  std::vector<std::string> completion_names() const;
  std::string banner() const;

 private:
  template <class W>
  friend struct Ops;

  bool meta(const std::string& line, uint32_t id);
  bool clauses(uint32_t id);
  // Rebuilds the model from `srcs`; diagnostics for the sources from index
  // `first_new` on (and every error) are printed. Null on error.
  std::shared_ptr<Model> build(const std::vector<Source>& srcs, size_t first_new, std::vector<std::string>& redefined);
  bool apply_domain_change(std::vector<Source> srcs, size_t first_new, const std::vector<std::string>& what);
  // Installs model m built with new clauses (`why`: how they change the
  // model, empty when they do not): the belief is reset, or kept by replaying
  // its history on m. Prints what happened when the belief had moved.
  void install_model(std::shared_ptr<Model> m, const std::string& why);
  void reset_belief();
  bool replay(bool exact);
  // The clock after the events of the history: the last event's time, or 0.
  support::Num history_time() const;
  bool undo(support::Loc at);
  bool watch(const std::string& arg, support::Loc at, uint32_t id);
  bool unwatch(const std::string& arg, support::Loc at, uint32_t id);
  // Parses and checks a formula typed after a meta command (at byte `off` of
  // input `id`); null (diagnostics printed) when it is not a formula.
  ast::T meta_formula(uint32_t id, size_t off, const std::string& text);
  // Drops watched formulas the domain no longer makes sense of (saying so).
  void recheck_watches();
  // Prints the watched beliefs (after a command that changed the belief).
  void print_watches();
  // The watched formulas' beliefs now (value, exact text), in the order added.
  std::vector<std::pair<double, std::string>> watch_values();
  std::string belief_text(const std::pair<double, std::string>& v) const;
  // Adds "bel" (and under :exact "exact") with the watched beliefs to an event object.
  void add_watches(json& j);
  // The lines "  bel(F) = p" of the watched formulas.
  void print_watch_lines();
  bool read_file_source(const std::string& path, Source& out, support::Loc at);

  void error(support::Loc loc, const std::string& msg);
  void print_diags(support::Diagnostics& ds);
  void message(const std::string& msg);
  void print_help();

  SessionState st_;
  bool colour_, interactive_;
  bool exact_ = false;
  bool json_ = false;
  uint64_t seed_ = 0;
  bool quit_ = false;
  int input_no_ = 0;
};

}  // namespace pg::cli::repl

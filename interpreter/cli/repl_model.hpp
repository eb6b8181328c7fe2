// The REPL's model: the domain built from the loaded files and the clauses
// typed in, with the engine, the belief updaters and the initial belief that
// depend on it. A change of the declarations rebuilds it whole (never
// patches it: Engine and Updater cache by pointer); the session then keeps
// its belief or resets it (repl_model_change.hpp says which).
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "belief/belief.hpp"
#include "cli/repl_output.hpp"
#include "domain/domain.hpp"
#include "grammar/syntax.hpp"
#include "semantics/engine.hpp"
#include "support/weight.hpp"

namespace pg::cli::repl {

struct Context;

// Everything derived from the session's sources.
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

// Reads file `path` into a new source (errors at `at`). False (reported) when it cannot.
bool read_file_source(const Output& out, const std::string& path, Source& src, support::Loc at);

// Builds the model of `srcs`; diagnostics for the sources from index
// `first_new` on (and every error) are printed, and the loader's
// redefinitions in them are added to `redefined`. Null on error.
// `params`: the parameter values given with repl --set.
std::shared_ptr<Model> build_model(const Output& out, const std::vector<Source>& srcs, size_t first_new,
                                   std::vector<std::string>& redefined,
                                   const std::map<std::string, syntax::SynTerm>& params = {});

// Whether f is a formula of domain d; else reports at `loc` that `who`
// ("bel(F)", "':watch'") needs one.
bool require_formula(const Output& out, const domain::Domain& d, ast::T f, support::Loc loc, const std::string& who);

// Makes `srcs` (the session's sources with new files from `first_new` on)
// the session's sources: rebuilds the model, prints `what` and the
// redefinitions, and keeps or resets the belief. False (nothing changed) on error.
bool apply_domain_change(Context& cx, std::vector<Source> srcs, size_t first_new, const std::vector<std::string>& what);

// Adds the declarations `pick` among the clauses `cl` of input `id` to the
// session (as apply_domain_change, saying what each one defined or added).
bool add_declarations(Context& cx, uint32_t id, const std::vector<syntax::SynTerm>& cl, const std::vector<size_t>& pick);

}  // namespace pg::cli::repl

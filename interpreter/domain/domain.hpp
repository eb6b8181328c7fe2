// The loaded domain: declarations of fluents, actions, procedures, processes,
// initial values and queries, lowered from the syntax tree to core terms.
#pragma once
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "ast/term.hpp"
#include "domain/params.hpp"
#include "grammar/syntax.hpp"
#include "support/diagnostics.hpp"

namespace pg::domain {

using ast::Sym;
using ast::T;
using support::Loc;
using support::Num;

// name/arity packed in one integer.
inline uint64_t sig(Sym name, uint32_t arity) { return (uint64_t(name) << 8) | arity; }
std::string sig_text(Sym name, uint32_t arity);  // "foo/2"

enum class FluentType { Bool, Number, Enum, Any };

struct FluentDecl {
  Sym name = 0;
  uint32_t arity = 0;
  std::vector<T> param_domains;  // per argument: a domain-name atom, a list, or a variable
  FluentType type = FluentType::Bool;
  std::vector<T> values;  // for Enum: the allowed constants
  bool observable = false;
  bool builtin = false;
  Loc loc;
  const syntax::SynTerm* syn = nullptr;
};

struct ActionDecl {
  Sym name = 0;
  uint32_t arity = 0;
  T head = nullptr;     // e.g. goto(L)
  T effects = nullptr;  // list of effects (nil when none)
  Loc loc;
  const syntax::SynTerm* syn = nullptr;
};

struct PossDecl {
  T head = nullptr;
  T cond = nullptr;
  Loc loc;
};

struct ProcDecl {
  Sym name = 0;
  uint32_t arity = 0;
  T head = nullptr;
  std::vector<Sym> params;
  T body = nullptr;
  Loc loc;
  bool from_stdlib = false;
  const syntax::SynTerm* syn = nullptr;
};

struct InitDecl {
  T fluent = nullptr;  // ground fluent key
  std::vector<std::pair<Num, T>> dist;  // (weight, value); one entry when certain
  Loc loc;
  const syntax::SynTerm* syn = nullptr;
};

struct ProcessDecl {
  T name = nullptr;   // the atom sent to reg(fork)
  T model = nullptr;  // the model program (usually a procedure call)
  Loc loc;
};

struct QueryDecl {
  std::string name;
  T expr = nullptr;
  Loc loc;
};

// The elements of a domain (Domain::domain_elems). A named domain's are the
// domain's own vector, not copied at every quantifier, foreach or pickBest;
// bool's and a list's are computed, and owned here. False when the domain is
// unknown. A view of a named domain lasts as long as the domain
// is not redefined (the REPL replaces domains between commands only).
class DomainElems {
 public:
  DomainElems() = default;  // unknown
  explicit DomainElems(const std::vector<T>* named) : named_(named) {}
  explicit DomainElems(std::vector<T> computed) : computed_(std::move(computed)), known_(true) {}
  explicit operator bool() const { return named_ || known_; }
  const std::vector<T>& operator*() const { return named_ ? *named_ : computed_; }
  const std::vector<T>* operator->() const { return &**this; }

 private:
  const std::vector<T>* named_ = nullptr;
  std::vector<T> computed_;
  bool known_ = false;  // computed_ holds the elements
};

class Domain {
 public:
  Domain();

  std::unordered_map<uint64_t, ActionDecl> actions;
  std::unordered_map<uint64_t, std::vector<PossDecl>> poss;
  std::unordered_map<uint64_t, ProcDecl> procs;
  std::map<Sym, std::vector<T>> domains;  // finite domains by name
  std::unordered_map<Sym, Loc> domain_locs;
  std::vector<InitDecl> inits;
  std::vector<std::pair<T, Loc>> initial_beliefs;
  std::vector<ProcessDecl> processes;
  std::vector<QueryDecl> queries;
  std::vector<std::pair<T, Loc>> observable_decls;
  // Parameters (param/2) by name, and the values --set / --sweep give them
  // (set before loading; see params.hpp).
  std::map<std::string, ParamDecl> params;
  std::map<std::string, syntax::SynTerm> param_overrides;
  // Files loaded so far, by canonical path: an include of one of them is
  // skipped (each file is read once, so a file included from two places, or
  // a cycle of includes, defines nothing twice).
  std::set<std::string> files;
  // Every clause read, in order (syntax kept for the checker).
  std::vector<std::unique_ptr<syntax::SynTerm>> clauses;

  // Declares (or redeclares) a fluent: how every fluent enters `fluents_`,
  // so that fluent() and default_value() can answer from fluent_names_.
  void declare_fluent(const FluentDecl& f);
  // The declared fluents by sig(name, arity), for the readers that list them all.
  const std::unordered_map<uint64_t, FluentDecl>& fluents() const { return fluents_; }
  // An observable/1 declaration `o`: the fluents of o's name (of o's arity
  // unless o is an atom) become observable. (fluent_names_ does not record
  // observability, so this need not go through declare_fluent.)
  void mark_observable(T o);
  const FluentDecl* fluent(Sym name, uint32_t arity) const;
  const ActionDecl* action(Sym name, uint32_t arity) const;
  const ProcDecl* proc(Sym name, uint32_t arity) const;
  bool is_builtin_action(Sym name, uint32_t arity) const;
  // The value a fluent key has when nothing set it.
  T default_value(T key) const;
  // Elements of a domain given as a domain name or a list; nullopt if unknown.
  DomainElems domain_elems(T d) const;
  bool has_processes() const { return !processes.empty(); }
  // Whether `key` (ground fluent term) is directly observable.
  bool observable(T key) const;

 private:
  void add_builtins();
  // Written only by declare_fluent (and mark_observable), so that
  // fluent_names_ stays in step with it.
  std::unordered_map<uint64_t, FluentDecl> fluents_;
  T zero_ = nullptr;  // the number 0, interned once (the default of number fluents)
  // By symbol: the fluents of this name. Most of what the engine asks
  // fluent() about are constants and constructors (arguments of actions and
  // fluent keys), and default_value() needs only the type: both are
  // answered without a probe of `fluents_` unless several arities share
  // the name.
  struct NameInfo {
    uint8_t count = 0;  // arities declared with this name: 0, 1, or 2 for several
    uint32_t arity = 0;  // the one arity (count 1)
    FluentType type = FluentType::Any;  // its type (count 1)
  };
  std::vector<NameInfo> fluent_names_;
};

// Options for loading.
struct LoadOptions {
  bool with_stdlib = true;
  bool allow_redefine = false;  // REPL: a new definition replaces the old one
};

// Lowers a syntax term to an interned core term (recording locations).
T lower(const syntax::SynTerm& s, support::Diagnostics& diags);
// Lowering with source occurrences (ast/occurrence.hpp), as the loader does
// for every clause: statements are interned per occurrence, and a formula or
// expression on its own becomes an occurrence (runtime errors in a query or
// a watch from the command line are located there).
T lower_located(const syntax::SynTerm& s, support::Diagnostics& diags);

// Loads clauses of one parsed source into `d`. Includes are resolved relative
// to `base_dir`. Redefinitions are reported (errors, or notes when allowed).
// `redefined` (optional) receives "procedure 'p/0'"-style names that replaced old ones.
void load_clauses(Domain& d, std::vector<syntax::SynTerm> clauses, const std::string& base_dir,
                  support::Diagnostics& diags, const LoadOptions& opt,
                  std::vector<std::string>* redefined = nullptr, int include_depth = 0);

// Reads, parses and loads a file ("-" = standard input).
bool load_file(Domain& d, const std::string& path, support::Diagnostics& diags, const LoadOptions& opt);
// Parses and loads source text under a display name.
bool load_text(Domain& d, const std::string& name, const std::string& text, support::Diagnostics& diags,
               const LoadOptions& opt, std::vector<std::string>* redefined = nullptr);
// Loads the embedded stdlib (prelude).
void load_stdlib(Domain& d, support::Diagnostics& diags);
// Builds the kernel's dispatch procedure from the process/2 table. Call after loading.
void finish(Domain& d);

}  // namespace pg::domain

// The declarations the REPL accepts as typed input, and the bookkeeping of
// what each one declares ("defined procedure 'p/0'", "added a precondition
// of 'a/0'", "redefined domain 'w'").
//
// The kinds are the clause-kind table of domain/clause_kinds.hpp, which the
// loader and the checker use too.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "domain/clause_kinds.hpp"
#include "domain/domain.hpp"
#include "grammar/syntax.hpp"

namespace pg::cli::repl {

using domain::ClauseKind;

// The kind of declaration `c` is (name and arity, as in a file), or none
// (then `c` is a command or not a valid input).
std::optional<ClauseKind> clause_kind(const syntax::SynTerm& c);

// Why a declaration of kind k cannot be typed into the REPL, or "" when it
// can: param/2 is a file's (its value is substituted as the file loads).
std::string not_typable(ClauseKind k);

// Whether a clause of kind k defines something by name (a procedure, a
// fluent, ...: a second one redefines it) rather than adding to what is
// there (a precondition, an initial value, ...).
bool defines(ClauseKind k);

// "name/arity" of a clause head (an atom has arity 0).
std::string head_sig(const syntax::SynTerm& h);

// One declaration typed in: what it declares, in the words the domain loader
// uses for redefinitions ("procedure 'p/0'").
struct Declared {
  ClauseKind kind = ClauseKind::Proc;
  std::string what;
  std::string name;        // the declared name (for domain/2: the domain)
  bool redefines = false;  // known to redefine (the loader does not say so for domains)
};

// The record of declaration `c` of kind `k`.
Declared declared(const syntax::SynTerm& c, ClauseKind k);

// Marks the domain/2 declarations of a domain that `current` has already as
// redefinitions (the loader replaces domains silently).
void mark_domain_redefinitions(std::vector<Declared>& ds, const domain::Domain& current);

// "defined X", "redefined X" (marked, or X among the loader's `redefined`)
// or "added X".
std::string declared_message(const Declared& dc, const std::vector<std::string>& redefined);

}  // namespace pg::cli::repl

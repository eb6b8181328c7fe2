// Named constants of a domain: `param(Name, Default).` (LANGUAGE.md §2).
// A parameter stands for its value wherever a number or constant is: the
// loader replaces every occurrence of the atom Name in the clauses by the
// value's syntax (at the occurrence's location) before lowering and
// checking. `--set` and `--sweep` supply overrides before loading.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "grammar/syntax.hpp"
#include "support/diagnostics.hpp"

namespace pg::domain {

class Domain;

struct ParamDecl {
  std::string name;
  syntax::SynTerm value;    // the value in force (the default, or the override)
  syntax::SynTerm default_value;
  support::Loc loc;
  bool overridden = false;
};

// Whether a parameter value is numeric (a number, or arithmetic on numbers);
// otherwise it is a constant (an atom).
bool param_is_number(const syntax::SynTerm& v);
// The value as text, e.g. "0.9", "-2", "high".
std::string param_text(const syntax::SynTerm& v);

// Declares the param/2 clauses among `clauses` (so that a parameter may be
// used before its declaration in the same file), applying d's overrides, and
// replaces the parameters' atoms in every clause by their values.
void apply_params(Domain& d, std::vector<syntax::SynTerm>& clauses, support::Diagnostics& diags);
// Replaces the parameters' atoms in one term (a --query given on the command line).
void substitute_params(const Domain& d, syntax::SynTerm& t);
// After loading: every override names a declared parameter ("did you mean"),
// and no parameter shares its name with a fluent, action, procedure or domain.
void check_params(const Domain& d, support::Diagnostics& diags);

}  // namespace pg::domain

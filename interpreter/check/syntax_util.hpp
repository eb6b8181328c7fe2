// Small helpers on syntax terms shared by the check passes: shapes, source
// text for messages, constant numbers, fluent look-up, scopes.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "grammar/syntax.hpp"
#include "support/num.hpp"

namespace pg::check {

using Scope = std::vector<std::string>;  // variables bound at a point of a clause

// 'name' (quoted for messages).
std::string q(const std::string& s);
// Whether `t` is the compound name/arity.
bool is_op(const syntax::SynTerm& t, const char* name, size_t arity);
bool in_scope(const Scope& sc, const std::string& v);
// A short source form of a syntax term for messages.
std::string text(const syntax::SynTerm& t);
// A number written as a literal or as arithmetic on literals (1 - 0.3, which
// is what `1 - prior` becomes with a param); nullopt otherwise (or on /0).
std::optional<support::Num> const_number(const syntax::SynTerm& t);
// Whether `t` has the shape of a formula (connective, comparison,
// quantifier, btest, true/false).
bool is_formula_syn(const syntax::SynTerm& t);
// The fluent declaration `t` refers to (name and arity), or null.
const domain::FluentDecl* fluent_of(const domain::Domain& d, const syntax::SynTerm& t);
// Whether `t` is a formula: formula-shaped, or a boolean fluent.
bool is_formula_term(const domain::Domain& d, const syntax::SynTerm& t);
// Whether `t` is the empty program or list (nil, []).
bool is_nil(const syntax::SynTerm& t);
// Whether the clause comes from the embedded prelude (not the user's files).
bool from_stdlib(const syntax::SynTerm& clause);
// "N argument(s)".
std::string arguments(size_t n);

// Known names for "did you mean": fluents, procedures and actions (user and
// built-in), processes, domains; each sorted.
std::vector<std::string> fluent_names(const domain::Domain& d);
std::vector<std::string> program_names(const domain::Domain& d);
std::vector<std::string> process_names(const domain::Domain& d);
std::vector<std::string> domain_names(const domain::Domain& d);

}  // namespace pg::check

// The passes of the static check, one file each; check_domain.cpp runs them
// in order. Each pass reads the loaded domain and the syntax of its clauses
// and reports what it finds; none of them changes the domain.
#pragma once
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "support/diagnostics.hpp"

namespace pg::check {

// names_pass.cpp: every name is declared and used with its arity, variables
// are bound, constructs have their shape (':=' only in effects, ndet has
// options, quantifiers and binders have domains), with "did you mean" for
// an unknown name.
void names_clause(const domain::Domain& d, const syntax::SynTerm& clause, support::Diagnostics& diags);
void names_program(const domain::Domain& d, const syntax::SynTerm& program, support::Diagnostics& diags);
// A term given outside the files: a formula when it has a formula's shape
// (or `as_formula`), else a value; or a query (dist, given).
void names_expression(const domain::Domain& d, const syntax::SynTerm& t, bool as_formula, support::Diagnostics& diags);
void names_query(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);

// values_pass.cpp: constants against declared types: values of enum and
// numeric fluents, constant probabilities in [0,1], the horizon of solve,
// waitTime's argument, initial values and distributions.
void values_clause(const domain::Domain& d, const syntax::SynTerm& clause, support::Diagnostics& diags);
void values_term(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);

// rp_pass.cpp: the GOLOG_rp restrictions (§6 of the paper) on a program and
// the procedures it calls: tests only on observable fluents (outside
// bel/btest), actions that change only observable fluents.
struct RpViolation {
  support::Loc loc;
  std::string message;
};
// `where` names the program in messages ("GOLOG_rp main program 'main'").
std::vector<RpViolation> rp_violations(const domain::Domain& d, const syntax::SynTerm& program, const std::string& where,
                                       const std::string& skip_proc = "");

// belief_place.cpp: bel/btest only where there is a belief state: not in a
// process model (or a procedure it calls) and not in a poss/2 condition.
void check_belief_places(const domain::Domain& d, support::Diagnostics& diags);

// fork_pass.cpp: send(fork, Name) with a constant Name that no process/2
// declares (a warning naming the declared processes).
void check_fork_names(const domain::Domain& d, support::Diagnostics& diags);
void check_fork_names_in(const domain::Domain& d, const syntax::SynTerm& program, support::Diagnostics& diags);

// loop_pass.cpp: loops that can never wait: a procedure that calls itself on
// every path with nothing that can wait before the call, and a while whose
// condition is always true and whose body can neither finish nor wait
// (warnings). With `main` given, only in what main, the process models and
// the initial beliefs reach (through procedure calls).
void check_loops(const domain::Domain& d, const std::string& main, support::Diagnostics& diags);

}  // namespace pg::check

// The options of the REPL's project(P, Options): horizon(T), max_steps(N),
// query(F) (repeatable) and explain (CLI.md "Analysis": where the mass that
// is not final went), in a list.
#pragma once
#include <vector>

#include "domain/domain.hpp"
#include "grammar/syntax.hpp"
#include "projection/report.hpp"
#include "projection/stepper.hpp"
#include "semantics/engine.hpp"
#include "support/diagnostics.hpp"

namespace pg::cli::repl {

struct ProjectOptions {
  projection::Limits lim;
  std::vector<projection::QuerySpec> queries;  // the domain's query/2 clauses unless query(F) is given
};

// Reads `opts` (a list; the second argument of project/2) for a projection
// from the belief at time `now` whose observable state is `s`: horizon(T) is a
// time (T >= now, evaluated in s) past which runs are cut, max_steps(N) cuts
// runs longer than N transitions, query(F) reports the query/2 clause named F
// or formula/expression F instead of the domain's queries. False, with
// diagnostics in `diags`, on a bad option.
bool read_project_options(const domain::Domain& d, semantics::Engine& e, semantics::State s, const support::Num& now,
                          const syntax::SynTerm& opts, ProjectOptions& out, support::Diagnostics& diags);

// The domain's query/2 clauses, in order.
std::vector<projection::QuerySpec> domain_queries(const domain::Domain& d);

}  // namespace pg::cli::repl

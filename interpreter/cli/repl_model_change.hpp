// Whether a declaration typed into the REPL (or loaded with :load) changes the
// model the belief state was computed with. A procedure that nothing of the
// model reaches (the kernel, the process models, initial_belief programs), a
// query or an observable declaration leaves the belief valid; everything else
// (fluents, actions, preconditions, initial values, domains, processes,
// includes, the model's own procedures) does not.
#pragma once
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "grammar/syntax.hpp"

namespace pg::cli::repl {

// Why clause `c` changes the model (e.g. "fluent 'wet/0' changes the model");
// empty when it does not. `before` is the domain without the clause, `after`
// the domain with it (a procedure counts when either one's model reaches it).
std::string model_change(const domain::Domain& before, const domain::Domain& after, const syntax::SynTerm& c);

// The first reason among `clauses` (empty when none changes the model).
std::string model_change(const domain::Domain& before, const domain::Domain& after,
                         const std::vector<const syntax::SynTerm*>& clauses);

}  // namespace pg::cli::repl

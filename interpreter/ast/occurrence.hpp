// Source occurrences of program statements. Terms are hash-consed, so two
// equal terms at two places in the source are one term, and a location
// stored per term can only be the first one read. Statements (tests, if,
// while, prob, let, foreach, withPol, conc, solve and the choice points) are
// therefore interned together with an occurrence id (Node::occ): equal
// statements at two places are two terms, each knowing its own place, and
// each occurrence records where its subterms (expressions, formulas,
// variables) were read. The engine names the location of a runtime error
// from the statement it is turning (semantics::Engine::fail).
#pragma once
#include <cstdint>

#include "ast/term.hpp"
#include "support/source.hpp"

namespace pg::ast {

// Whether terms of this op are statements, interned per occurrence.
bool is_statement_op(Op op);

// A new occurrence read at `loc` (thread-safe).
uint32_t new_occurrence(support::Loc loc);
// The one occurrence of the statements built at run time at `loc` (a
// prelude procedure's body expanded at the user's call): the same id every
// time, so that an expansion repeated after a collection freed the first
// one is the same term (thread-safe; one entry per source location).
uint32_t site_occurrence(support::Loc loc);
// Notes that `sub` was read at `loc` inside occurrence `occ`.
void note_subterm(uint32_t occ, T sub, support::Loc loc);
// The location of an occurrence, or of a subterm inside it (unknown when
// `sub` was not read there: a term built at run time).
support::Loc occurrence_loc(uint32_t occ);
support::Loc subterm_loc(uint32_t occ, T sub);

// The statement t (a compound) as occurrence `occ`.
T with_occurrence(T t, uint32_t occ);
// t with every statement in it moved to occurrence `occ` (the body of a
// prelude procedure, located at the user's call).
T relocate(T t, uint32_t occ);

}  // namespace pg::ast

// The forms of a projection query (LANGUAGE.md §4): a formula (probability),
// a numeric expression (expectation), dist(E) (the distribution of E's
// value), and given(Q, G) (Q conditioned on formula G).
#pragma once
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "semantics/engine.hpp"
#include "support/num.hpp"

namespace pg::projection {

enum class QueryKind { Probability, Expectation, Distribution };

struct QueryForm {
  QueryKind kind = QueryKind::Probability;
  ast::T expr = nullptr;  // E (for dist(E): the expression whose value is distributed)
  ast::T cond = nullptr;  // G of given(..., G); nullptr: unconditioned
};

// The form of query term q: dist(E), given(E, G) (E itself may be dist(X) or
// a given, whose conditions are joined with &), else a plain query.
QueryForm query_form(const domain::Domain& d, ast::T q);

// One value of a dist(E) query, kept without terms (so that it may leave a
// thread's private generation): a number, or the canonical text of a term.
struct DistValue {
  bool is_num = false;
  support::Num num;
  std::string text;  // canonical text (also for numbers)
};
// The canonical order of values: numbers first, ascending; then every other
// value (true, false, constants, compound terms) by its canonical text.
bool dist_less(const DistValue& a, const DistValue& b);
bool dist_same(const DistValue& a, const DistValue& b);

// The value of E in state s as a DistValue (a formula gives true or false).
DistValue dist_value(semantics::Engine& e, const QueryForm& f, semantics::State s);

}  // namespace pg::projection

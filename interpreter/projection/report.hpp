// Turning a projection outcome into the numbers a user asked for: the three
// masses and every query (probability or expectation), as doubles and, under
// --exact, as fractions.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "projection/exact.hpp"
#include "projection/explain.hpp"
#include "projection/query_form.hpp"

namespace pg::projection {

struct QuerySpec {
  std::string name;
  T expr = nullptr;
  // A query given on the command line: its own text (<query>:1:1), where
  // an error evaluating it is located (its terms are interned, so a part of
  // it that also occurs in the file would point into the file).
  support::Loc cli{};
};

// Locates a runtime error met evaluating q (see QuerySpec::cli).
inline void locate_query_error(semantics::RuntimeError& err, const QuerySpec& q) {
  if (q.cli.known() && err.loc.file != q.cli.file) err.loc = q.cli;
}

// One value of a dist(E) query with its mass (or, under given, its
// conditional probability).
struct DistEntry {
  DistValue value;
  double p = 0;
  std::string exact;  // fraction under --exact
  std::optional<std::pair<double, double>> interval;  // sampling only
};

struct QueryResult {
  std::string name;
  std::string formula;  // canonical text of the expression
  bool probability = true;
  bool distribution = false;  // dist(E): `values` instead of `value`
  std::optional<double> value;  // nullopt: expectation with no final run, or given with P(G) = 0
  std::string exact;            // fraction under --exact
  std::optional<std::pair<double, double>> interval;  // sampling only
  std::vector<DistEntry> values;  // dist(E), in the canonical order of values
  bool undefined = false;         // given(E, G) with P(G) = 0 (value null, values empty)
};

struct Report {
  std::string program;
  double final = 0, blocked = 0, cut = 0;
  std::string final_exact, blocked_exact, cut_exact;
  std::vector<QueryResult> queries;
  Stats stats;
  std::optional<uint64_t> samples;
  std::optional<uint64_t> seed;
  std::optional<Explanation> explain;  // --explain
  // solve (LANGUAGE.md §8): the expected value of U at the end of the solve
  // under the optimal policy, over all runs (a run that never begins a solve
  // adds 0; several solves on one run add up); nullopt without solve.
  std::optional<double> policy_value;
  std::string policy_value_exact;
  // The projection stopped at a mistake in the program (LANGUAGE.md: a
  // runtime error): the message and where; nothing else is meaningful then.
  // The drivers hand it up as a value and the CLI prints it.
  std::optional<semantics::RuntimeError> error;
};

// A report of a projection that stopped at `err`.
inline Report failed_report(semantics::RuntimeError err) {
  Report r;
  r.error = std::move(err);
  return r;
}

// The error an outcome carries, if any.
template <class W>
std::optional<semantics::RuntimeError> error_of(const Outcome<W>& o) {
  if (!o.error) return std::nullopt;
  return semantics::RuntimeError{o.error_loc, o.error_message};
}

// The additive parts of a report: masses and, per query, the mass where a
// formula holds or the sum of w * value (for expectations), restricted to
// the final runs where the query's condition holds; the mass of those runs
// (`cond`); and for dist(E) the mass of each value.
template <class W>
struct QuerySum {
  W acc{};
  W cond{};
  std::vector<std::pair<DistValue, W>> dist;  // unordered; merged by report_from_sums
};
template <class W>
struct Sums {
  W final{}, blocked{}, cut{};
  std::vector<QuerySum<W>> acc;
  Stats stats;
  bool explained = false;  // --explain: `explain` holds the blocked and cut ends
  ExplainSums<W> explain;
  W policy{};  // sum of mass * value over the solves begun
  bool has_policy = false;
  std::optional<semantics::RuntimeError> error;  // as Report::error (the part's outcome, or a query's value)
};

template <class W>
Sums<W> query_sums(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs,
                   const std::function<const semantics::BeliefView*(const void*)>& bel);
// An outcome with an error gives sums with that error; so does a query whose
// value is a runtime error in a final state.
// Adds the parts in order (so a fixed order gives bit-identical results) and
// normalises; the first part with an error makes the report that error.
template <class W>
Report report_from_sums(const domain::Domain& d, const std::vector<Sums<W>>& parts, const std::vector<QuerySpec>& qs,
                        bool exact);

// Evaluates in each final configuration's state (with its belief, if `bel`
// is given, for bel/btest queries). An error is the report's error.
template <class W>
Report make_report(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs, bool exact,
                   const std::function<const semantics::BeliefView*(const void*)>& bel);

}  // namespace pg::projection

// Printing a solve policy (pgolog policy, the REPL's solve): text, JSON and
// Graphviz dot.
#pragma once
#include <iostream>
#include <string>

#include "projection/policy.hpp"

namespace pg::cli {

// The whole policy: its value, then each choice point once.
void print_policy_text(const projection::Policy& p, const std::string& program, const std::string& file, bool exact);
void print_policy_json(const projection::Policy& p, const std::string& program, bool exact);
void print_policy_dot(const projection::Policy& p, const std::string& program);
// The REPL's solve(P, H, U): the policy's value and its first choice points
// (text), or the whole policy (JSON).
void print_solve_summary(const projection::Policy& p, const support::Num& now, bool exact, bool json);
// One choice point's lines (its options with their values, the one taken
// marked, and, with_next, the choice points that can follow).
void print_policy_node(const projection::Policy& p, size_t i, bool exact, bool with_next, std::ostream& out);

}  // namespace pg::cli

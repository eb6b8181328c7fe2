// Shared helpers for the unit tests that project whole programs: the
// starting configurations of a program from a World's initial situations,
// and the final mass by the printed value of an expression.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "projection/exact.hpp"
#include "projection/stepper.hpp"
#include "support/weight.hpp"
#include "test_helpers.hpp"

namespace pgtest {

inline std::vector<pg::projection::Start> starts_for(World& w, pg::ast::T prog) {
  std::vector<pg::projection::Start> st;
  for (auto& [wt, s] : w.eng().initial_states())
    st.push_back(pg::projection::Start{wt, pg::projection::Config{prog, s, nullptr, 0}});
  return st;
}

template <class W>
std::map<std::string, W> finals_by(World& w, const pg::projection::Outcome<W>& o, const char* expr) {
  std::map<std::string, W> m;
  for (auto& f : o.finals) m[pg::ast::show(w.eng().value(term(expr), f.s))] += f.w;
  return m;
}

}  // namespace pgtest

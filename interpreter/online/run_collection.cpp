#include "online/run_collection.hpp"

#include <unordered_set>
#include <vector>

namespace pg::online {

bool mentions_solve(const domain::Domain& d, ast::T prog) {
  std::vector<ast::T> stack{prog};
  for (auto& [k, p] : d.procs) stack.push_back(p.body);
  for (auto& pm : d.processes) stack.push_back(pm.model);
  std::unordered_set<ast::T> seen;
  while (!stack.empty()) {
    ast::T t = stack.back();
    stack.pop_back();
    if (!t || !seen.insert(t).second) continue;
    if (t->op == ast::Op::Solve || t->op == ast::Op::Solving) return true;
    for (ast::T a : t->args()) stack.push_back(a);
  }
  return false;
}

}  // namespace pg::online

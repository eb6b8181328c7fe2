#include "ast/occurrence.hpp"

#include <map>
#include <mutex>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace pg::ast {

namespace {
struct Occurrence {
  support::Loc loc;
  std::unordered_map<T, support::Loc> subterms;  // the first place each was read
};
struct Occurrences {
  std::mutex m;
  std::vector<Occurrence> all{1};  // id 0: no occurrence
  std::map<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>, uint32_t> sites;  // site_occurrence
};
Occurrences& occurrences() {
  static Occurrences* o = new Occurrences;
  return *o;
}
}  // namespace

bool is_statement_op(Op op) {
  switch (op) {
    case Op::Test: case Op::If: case Op::While: case Op::Prob: case Op::Let: case Op::Foreach:
    case Op::WithPol: case Op::Conc: case Op::Solve: case Op::Ndet: case Op::PickBest:
      return true;
    case Op::User: case Op::Nil: case Op::Cons: case Op::Print: case Op::Solving: case Op::True:
    case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some:
    case Op::All: case Op::Bel: case Op::BTest: case Op::Add: case Op::Sub: case Op::Mul:
    case Op::Div: case Op::Minus: case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg:
    case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead: case Op::TossTail:
    case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  return false;
}

uint32_t new_occurrence(support::Loc loc) {
  Occurrences& o = occurrences();
  std::lock_guard<std::mutex> g(o.m);
  o.all.push_back(Occurrence{loc, {}});
  return static_cast<uint32_t>(o.all.size() - 1);
}

uint32_t site_occurrence(support::Loc loc) {
  Occurrences& o = occurrences();
  std::lock_guard<std::mutex> g(o.m);
  auto [it, fresh] = o.sites.emplace(std::make_tuple(loc.file, loc.line, loc.col, loc.len), 0);
  if (fresh) {
    o.all.push_back(Occurrence{loc, {}});
    it->second = static_cast<uint32_t>(o.all.size() - 1);
  }
  return it->second;
}

void note_subterm(uint32_t occ, T sub, support::Loc loc) {
  Occurrences& o = occurrences();
  std::lock_guard<std::mutex> g(o.m);
  if (occ < o.all.size()) o.all[occ].subterms.emplace(sub, loc);
}

support::Loc occurrence_loc(uint32_t occ) {
  Occurrences& o = occurrences();
  std::lock_guard<std::mutex> g(o.m);
  return occ < o.all.size() ? o.all[occ].loc : support::Loc{};
}

support::Loc subterm_loc(uint32_t occ, T sub) {
  Occurrences& o = occurrences();
  std::lock_guard<std::mutex> g(o.m);
  if (occ >= o.all.size()) return {};
  auto it = o.all[occ].subterms.find(sub);
  return it == o.all[occ].subterms.end() ? support::Loc{} : it->second;
}

T with_occurrence(T t, uint32_t occ) {
  if (!t->is_compound() || t->occ == occ) return t;
  return compound_at(t->name, t->args(), occ);
}

T relocate(T t, uint32_t occ) {
  if (!t->is_compound()) return t;
  ArgBuf args(t->arity);
  bool same = true;
  for (size_t i = 0; i < t->arity; ++i) {
    args[i] = relocate(t->arg(i), occ);
    same = same && args[i] == t->arg(i);
  }
  uint32_t o = t->occ ? occ : 0;
  if (same && o == t->occ) return t;
  return compound_at(t->name, std::span<const T>(args.data(), t->arity), o);
}

}  // namespace pg::ast

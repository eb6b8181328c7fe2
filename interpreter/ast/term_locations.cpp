// Locations: where a term was first read (loc_of, set_loc).
#include "ast/term.hpp"

#include <unordered_map>

namespace pg::ast {
namespace {

// Never destroyed, like the terms it names.
std::unordered_map<const Node*, support::Loc>& locs() {
  static auto* m = new std::unordered_map<const Node*, support::Loc>;
  return *m;
}

}  // namespace

support::Loc loc_of(T t) {
  auto& m = locs();
  auto it = m.find(t);
  return it == m.end() ? support::Loc{} : it->second;
}

void set_loc(T t, support::Loc loc) {
  if (!loc.known()) return;
  locs().emplace(t, loc);
}

}  // namespace pg::ast

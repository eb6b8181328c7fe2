// The bookkeeping shared by the two collected intern tables (terms in
// ast/term.cpp, states in semantics/state.cpp): a young generation (the
// first id in it, how many young nodes exist, how many were freed) and the
// sweep of a store's young nodes. Nodes have `uint64_t id` and
// `mutable bool marked`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pg::support {

struct Generation {
  static constexpr uint64_t kClosed = UINT64_MAX;
  uint64_t young_from = kClosed;  // first id of the young generation
  size_t young = 0, collected = 0;

  bool is_open() const { return young_from != kClosed; }
  // Opens a scope whose young nodes are those with ids after next_id.
  bool open(uint64_t next_id) {
    if (is_open()) return false;
    young_from = next_id + 1;
    young = 0;
    return true;
  }
  void close() {
    young_from = kClosed;
    young = 0;
  }
  bool young_id(uint64_t id) const { return id >= young_from; }
  // Counts a newly interned node; true when it is young (to be tracked).
  bool track(uint64_t id) {
    if (id < young_from) return false;
    ++young;
    return true;
  }
  void freed(size_t n) {
    young -= n;
    collected += n;
  }
};

// Removes the young nodes that are not marked from `set` and frees them
// with free_node(n) (which must take the node out of use); clears the marks
// of the survivors, which stay in `young`. Returns how many were freed.
template <class Node, class Set, class Free>
size_t sweep_young(Set& set, std::vector<Node*>& young, uint64_t from, Free&& free_node) {
  if (young.empty()) return 0;
  size_t dead = 0;
  for (Node* n : young) dead += !n->marked;
  // Few dead nodes among many: each leaves the set on its own (a probe
  // each); else the set is rebuilt from its survivors (a pass over all).
  const bool one_by_one = dead * 2 < set.size();
  if (!one_by_one) set.erase_if([&](const Node* n) { return n->id >= from && !n->marked; });
  size_t keep = 0, freed = 0;
  for (Node* n : young) {
    if (n->marked) {
      n->marked = false;
      young[keep++] = n;
      continue;
    }
    if (one_by_one) set.erase(n->hash, n);
    n->id = 0;  // a freed slot is not young (and is never found: it left the set)
    free_node(n);
    ++freed;
  }
  young.resize(keep);
  return freed;
}

}  // namespace pg::support

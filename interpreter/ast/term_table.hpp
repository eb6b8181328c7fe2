// Internal to the term table (ast/term_*.cpp), not a public header: the
// storage of interned nodes shared by interning (term_interning.cpp) and
// collection (term_collection.cpp). Everything else includes ast/term.hpp.
#pragma once
#include "ast/term.hpp"

#include "support/flat_set.hpp"
#include "support/generation.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
// Freed nodes are poisoned so that a use of a collected term is reported.
#define PG_POISON(p, n) ASAN_POISON_MEMORY_REGION((p), (n))
#define PG_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION((p), (n))
#else
#define PG_POISON(p, n) ((void)(p), (void)(n))
#define PG_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace pg::ast::detail {

// Bump allocation of argument arrays: blocks are never returned (a freed
// array of up to Store::kFreeArity arguments is reused, see Store::free_args).
struct ArgArena {
  std::vector<std::unique_ptr<T[]>> blocks;
  size_t used = 0, cap = 0;
  T* alloc(size_t n) {
    if (used + n > cap) {
      cap = std::max<size_t>(n, 4096);
      blocks.push_back(std::unique_ptr<T[]>(new T[cap]));  // no zeroing: every slot is written
      used = 0;
    }
    T* p = blocks.back().get() + used;
    used += n;
    return p;
  }
};

// Storage for interned nodes: the lookup set, the nodes, their argument
// arrays, and for collection the young nodes (in creation order), freed node
// slots and freed argument arrays by arity (longer ones are not reused).
struct Store {
  support::FlatSet<const Node*> set;
  std::deque<Node> nodes;
  ArgArena args;
  std::vector<Node*> young;
  std::vector<Node*> free_nodes;
  static constexpr size_t kFreeArity = 8;
  std::vector<T*> free_args[kFreeArity + 1];

  // A new node (in a freed slot when there is one); term_interning.cpp.
  Node* alloc(Kind kind, Sym name, const Num* num, std::span<const T> a, uint32_t occ, size_t hash, uint64_t id);
  // Frees the young nodes (id >= from) that are not marked; clears marks;
  // term_collection.cpp.
  size_t sweep(uint64_t from);

  // The deque destroys every node, freed ones too (Num has a destructor).
  ~Store() {
    for (Node* n : free_nodes) PG_UNPOISON(n, sizeof(Node));
  }
};

// The shared intern table, split into shards by the top bits of the hash.
constexpr size_t kShards = 64;
struct Shard {
  Store store;
};
using Gen = support::Generation;
struct Table {
  Shard shards[kShards];
  std::atomic<uint64_t> next_id{0};
  Gen gen;
  std::atomic<int> privates{0};  // worker threads with a private generation
};
// Never destroyed: terms are referenced until the process ends.
Table& table();

// A worker thread's private terms (see private_begin in term.hpp): looked up
// after the frozen shared table, never seen by other threads.
struct Private {
  Store store;
  uint64_t next_id = 0;
  Gen gen;
};
extern constinit thread_local Private* tl_private;

// Empties the calling thread's cache of small compounds (term_interning.cpp);
// needed whenever node slots may be reused or the thread's table changes.
void clear_small_cache();

}  // namespace pg::ast::detail

// Collection: scopes of young terms, marking and sweeping (gc::), and the
// worker threads' private generations (private_begin/private_end).
#include "ast/term.hpp"
#include "ast/term_table.hpp"

#include <vector>

namespace pg::ast {
namespace detail {

size_t Store::sweep(uint64_t from) {
  return support::sweep_young(set, young, from, [&](Node* n) {
    if (n->arity > 0 && n->arity <= kFreeArity) {
      free_args[n->arity].push_back(const_cast<T*>(n->args_));
      PG_POISON(n->args_, n->arity * sizeof(T));
    }
    n->num = Num();  // releases an unbounded number
    free_nodes.push_back(n);
    PG_POISON(n, sizeof(Node));
  });
}

}  // namespace detail

using namespace detail;

namespace gc {
namespace {
Gen& gen() { return tl_private ? tl_private->gen : table().gen; }
uint64_t next_id() { return tl_private ? tl_private->next_id : table().next_id.load(); }
}  // namespace

bool open() {
  return gen().open(next_id());
}

void close() {
  gen().close();
  if (Private* pv = tl_private) {
    pv->store.young.clear();
  } else {
    for (Shard& sh : table().shards) sh.store.young.clear();
  }
}

bool is_open() { return gen().is_open(); }
size_t young_count() { return gen().young; }

void mark(T t) {
  const uint64_t from = gen().young_from;
  if (t->id < from || t->marked) return;
  thread_local std::vector<T> stack;
  stack.push_back(t);
  t->marked = true;
  while (!stack.empty()) {
    T x = stack.back();
    stack.pop_back();
    for (uint32_t i = 0; i < x->arity; ++i) {
      T a = x->args_[i];
      if (a->id >= from && !a->marked) {
        a->marked = true;
        stack.push_back(a);
      }
    }
  }
}

bool dead(T t) { return gen().young_id(t->id) && !t->marked; }

size_t sweep() {
  Gen& g = gen();
  if (!g.is_open()) return 0;
  const uint64_t from = g.young_from;
  size_t freed = 0;
  if (Private* pv = tl_private) {
    freed = pv->store.sweep(from);
  } else {
    for (Shard& sh : table().shards) freed += sh.store.sweep(from);
  }
  g.freed(freed);
  if (freed) clear_small_cache();
  return freed;
}

size_t collected_count() { return gen().collected; }

}  // namespace gc

void private_begin() {
  if (tl_private) return;
  Table& tb = table();
  tl_private = new Private;
  tl_private->next_id = tb.next_id.load();
  tb.privates.fetch_add(1);
  clear_small_cache();
}

void private_end() {
  if (!tl_private) return;
  clear_small_cache();
  delete tl_private;
  tl_private = nullptr;
  table().privates.fetch_sub(1);
}

bool in_private() { return tl_private != nullptr; }
bool shared_frozen() { return table().privates.load(std::memory_order_relaxed) > 0; }

}  // namespace pg::ast

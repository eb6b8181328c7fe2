#include "semantics/state.hpp"

#include "support/flat_set.hpp"
#include "support/generation.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <deque>
#include <mutex>
#include <unordered_set>

namespace pg::semantics {
namespace {

size_t mix(size_t h, size_t v) { return h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2)); }

struct Eq {
  bool operator()(const StateNode* a, const StateNode* b) const {
    return a->hash == b->hash && a->start.identical(b->start) && a->kv == b->kv;
  }
};

// State storage: lookup set, nodes, and for collection the young states
// and freed slots.
struct Store {
  support::FlatSet<const StateNode*> set;
  std::deque<StateNode> nodes;
  std::vector<StateNode*> young, free;

  StateNode* alloc(StateNode&& n) {
    StateNode* slot;
    if (!free.empty()) {
      slot = free.back();
      free.pop_back();
      *slot = std::move(n);
    } else {
      slot = &nodes.emplace_back(std::move(n));
    }
    slot->marked = false;
    return slot;
  }

  size_t sweep(uint64_t from) {
    return support::sweep_young(set, young, from, [&](StateNode* n) {
      n->kv.clear();
      n->start = Num();  // releases an unbounded number
      free.push_back(n);
    });
  }
};

constexpr size_t kShards = 8;  // (was 32: each shard costs start-up a few allocations and pages)
struct Shard {
  std::mutex m;
  Store store;
};
using Gen = support::Generation;
struct Table {
  Shard shards[kShards];
  std::atomic<uint64_t> next_id{0};
  Gen gen;
};
Table& table() {
  static Table* t = new Table;  // never destroyed: states live until exit
  return *t;
}

// A worker thread's private states (see ast::private_begin).
struct Private {
  Store store;
  uint64_t next_id = 0;
  Gen gen;
};
thread_local Private* tl_private = nullptr;

State intern(StateNode&& n) {
  n.hash = n.start.hash();
  for (auto& [k, v] : n.kv) n.hash = mix(mix(n.hash, k->id), v->id);
  n.hash = support::fmix64(n.hash);
  Table& tb = table();
  Eq eq;
  auto match = [&](const StateNode* x) { return eq(x, &n); };
  Shard& sh = tb.shards[n.hash >> 61];
  static_assert(kShards == 8, "the shard index is the hash's top 3 bits");
  if (Private* pv = tl_private) {
    if (const StateNode* f = sh.store.set.find(n.hash, match)) return f;  // frozen: no lock
    if (const StateNode* f = pv->store.set.find(n.hash, match)) return f;
    StateNode* slot = pv->store.alloc(std::move(n));
    slot->id = ++pv->next_id;
    if (pv->gen.track(slot->id)) pv->store.young.push_back(slot);
    pv->store.set.insert(slot->hash, slot);
    return slot;
  }
  // Threads work in private generations (above); the shared table is only
  // written by the main thread, while no private generation exists.
  if (const StateNode* f = sh.store.set.find(n.hash, match)) return f;
  if (ast::shared_frozen()) {
    // A thread without a private generation changing the frozen table: a bug.
    std::fprintf(stderr, "pgolog: internal error: a state was created outside the workers' private generations\n");
    std::abort();
  }
  StateNode* slot = sh.store.alloc(std::move(n));
  slot->id = tb.next_id.fetch_add(1, std::memory_order_relaxed) + 1;
  if (tb.gen.track(slot->id)) sh.store.young.push_back(slot);
  sh.store.set.insert(slot->hash, slot);
  return slot;
}

bool key_less(const std::pair<T, T>& a, const std::pair<T, T>& b) { return a.first->id < b.first->id; }

}  // namespace

State make_state(const domain::Domain& d, Num start, std::vector<std::pair<T, T>> kv) {
  std::stable_sort(kv.begin(), kv.end(), key_less);
  // Keep the last of equal keys, drop defaults.
  StateNode n;
  n.start = start;
  for (size_t i = 0; i < kv.size(); ++i) {
    if (i + 1 < kv.size() && kv[i + 1].first == kv[i].first) continue;
    T def = d.default_value(kv[i].first);
    if (kv[i].second == def) continue;
    if (def->is_num() && kv[i].second->is_num() && def->num == kv[i].second->num) continue;
    n.kv.push_back(kv[i]);
  }
  return intern(std::move(n));
}

T value_of(const domain::Domain& d, State s, T key) {
  auto it = std::lower_bound(s->kv.begin(), s->kv.end(), std::pair<T, T>{key, nullptr}, key_less);
  if (it != s->kv.end() && it->first == key) return it->second;
  return d.default_value(key);
}

State with_start(State s, Num t) {
  if (s->start.identical(t)) return s;
  StateNode n;
  n.start = t;
  n.kv = s->kv;
  return intern(std::move(n));
}

State with_updates(const domain::Domain& d, State s, const std::vector<std::pair<T, T>>& updates) {
  if (updates.empty()) return s;
  // The updates sorted by key, the last of equal keys winning; then merged
  // into the (sorted, default-free) entries of s in one pass. Only updated
  // entries can become defaults.
  std::vector<std::pair<T, T>> up(updates);
  std::stable_sort(up.begin(), up.end(), key_less);
  size_t k = 0;
  for (size_t i = 0; i < up.size(); ++i) {
    if (i + 1 < up.size() && up[i + 1].first == up[i].first) continue;
    up[k++] = up[i];
  }
  up.resize(k);
  auto is_default = [&](const std::pair<T, T>& e) {
    T def = d.default_value(e.first);
    if (e.second == def) return true;
    return def->is_num() && e.second->is_num() && def->num == e.second->num;
  };
  StateNode n;
  n.start = s->start;
  n.kv.reserve(s->kv.size() + up.size());
  size_t i = 0, j = 0;
  while (i < s->kv.size() || j < up.size()) {
    if (j == up.size() || (i < s->kv.size() && s->kv[i].first->id < up[j].first->id)) {
      n.kv.push_back(s->kv[i++]);
    } else {
      if (i < s->kv.size() && s->kv[i].first == up[j].first) ++i;  // replaced
      if (!is_default(up[j])) n.kv.push_back(up[j]);
      ++j;
    }
  }
  return intern(std::move(n));
}

size_t interned_states() {
  size_t shared = table().next_id.load() - table().gen.collected;
  if (Private* pv = tl_private) return shared + pv->store.set.size();
  return shared;
}

void private_begin() {
  if (tl_private) return;
  tl_private = new Private;
  tl_private->next_id = table().next_id.load();
}

void private_end() {
  delete tl_private;
  tl_private = nullptr;
}

namespace state_gc {
namespace {
Gen& gen() { return tl_private ? tl_private->gen : table().gen; }
}  // namespace

bool open() {
  return gen().open(tl_private ? tl_private->next_id : table().next_id.load());
}

void close() {
  gen().close();
  if (tl_private) {
    tl_private->store.young.clear();
  } else {
    for (Shard& sh : table().shards) sh.store.young.clear();
  }
}

size_t young_count() { return gen().young; }

void mark(State s) {
  if (s->id < gen().young_from || s->marked) return;
  s->marked = true;
  for (auto& [k, v] : s->kv) {
    ast::gc::mark(k);
    ast::gc::mark(v);
  }
}

bool dead(State s) { return gen().young_id(s->id) && !s->marked; }

size_t sweep() {
  Gen& g = gen();
  if (!g.is_open()) return 0;
  const uint64_t from = g.young_from;
  size_t freed = 0;
  if (tl_private) {
    freed = tl_private->store.sweep(from);
  } else {
    for (Shard& sh : table().shards) freed += sh.store.sweep(from);
  }
  g.freed(freed);
  return freed;
}

}  // namespace state_gc

}  // namespace pg::semantics

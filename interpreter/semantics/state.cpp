#include "semantics/state.hpp"

#include "support/flat_set.hpp"

#include <algorithm>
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

constexpr size_t kShards = 32;
struct Shard {
  std::mutex m;
  support::FlatSet<const StateNode*> set;
  std::deque<StateNode> nodes;
  std::vector<StateNode*> young, free;
};
struct Table {
  Shard shards[kShards];
  std::atomic<uint32_t> next_id{0};
  uint32_t young_from = UINT32_MAX;
  size_t young = 0, collected = 0;
};
Table& table() {
  static Table* t = new Table;  // never destroyed: states live until exit
  return *t;
}
bool g_lock = false;

State intern(StateNode&& n) {
  n.hash = n.start.hash();
  for (auto& [k, v] : n.kv) n.hash = mix(mix(n.hash, k->id), v->id);
  n.hash = support::fmix64(n.hash);
  Table& tb = table();
  Eq eq;
  auto match = [&](const StateNode* x) { return eq(x, &n); };
  thread_local support::FlatSet<const StateNode*> seen;  // lock-free first look (threads)
  if (g_lock)
    if (const StateNode* f = seen.find(n.hash, match)) return f;
  Shard& sh = tb.shards[n.hash >> 59];
  std::unique_lock<std::mutex> lock(sh.m, std::defer_lock);
  if (g_lock) lock.lock();
  if (const StateNode* f = sh.set.find(n.hash, match)) {
    if (g_lock) seen.insert(n.hash, f);
    return f;
  }
  StateNode* slot;
  if (!sh.free.empty()) {
    slot = sh.free.back();
    sh.free.pop_back();
    *slot = std::move(n);
  } else {
    slot = &sh.nodes.emplace_back(std::move(n));
  }
  StateNode& stored = *slot;
  stored.marked = false;
  stored.id = tb.next_id.fetch_add(1, std::memory_order_relaxed) + 1;
  if (stored.id >= tb.young_from) {
    sh.young.push_back(slot);
    ++tb.young;
  }
  sh.set.insert(stored.hash, &stored);
  if (g_lock) seen.insert(stored.hash, &stored);
  return &stored;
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
  std::vector<std::pair<T, T>> kv = s->kv;
  // updates override existing entries: append and let make_state keep the last
  for (auto& u : updates) kv.push_back(u);
  return make_state(d, s->start, std::move(kv));
}

size_t interned_states() { return table().next_id.load() - table().collected; }
void enable_thread_safety() { g_lock = true; }

namespace state_gc {

bool open() {
  Table& tb = table();
  if (g_lock || tb.young_from != UINT32_MAX) return false;
  tb.young_from = tb.next_id.load() + 1;
  tb.young = 0;
  return true;
}

void close() {
  Table& tb = table();
  tb.young_from = UINT32_MAX;
  tb.young = 0;
  for (Shard& sh : tb.shards) sh.young.clear();
}

size_t young_count() { return table().young; }

void mark(State s) {
  if (s->id < table().young_from || s->marked) return;
  s->marked = true;
  for (auto& [k, v] : s->kv) {
    ast::gc::mark(k);
    ast::gc::mark(v);
  }
}

bool dead(State s) { return s->id >= table().young_from && !s->marked; }

size_t sweep() {
  Table& tb = table();
  const uint32_t from = tb.young_from;
  if (from == UINT32_MAX) return 0;
  size_t freed = 0;
  for (Shard& sh : tb.shards) {
    if (sh.young.empty()) continue;
    sh.set.erase_if([&](const StateNode* n) { return n->id >= from && !n->marked; });
    size_t keep = 0;
    for (StateNode* n : sh.young) {
      if (n->marked) {
        n->marked = false;
        sh.young[keep++] = n;
        continue;
      }
      n->id = 0;
      n->kv.clear();
      sh.free.push_back(n);
      ++freed;
    }
    sh.young.resize(keep);
  }
  tb.young -= freed;
  tb.collected += freed;
  return freed;
}

}  // namespace state_gc

}  // namespace pg::semantics

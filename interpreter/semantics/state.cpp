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

// Storage for one kind of interned node (fluent parts, states): lookup set,
// nodes, and for collection the young nodes and freed slots.
template <class N>
struct Store {
  support::FlatSet<const N*> set;
  std::deque<N> nodes;
  std::vector<N*> young, free;

  N* alloc(N&& n) {
    N* slot;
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
    return support::sweep_young(set, young, from, [&](N* n) {
      *n = N{};  // releases the entries, an unbounded start
      free.push_back(n);
    });
  }
};

using Gen = support::Generation;
// One table per kind of node (the shared one; a worker's private one).
template <class N>
struct Table {
  Store<N> store;
  uint64_t next_id = 0;
  Gen gen;
};
struct Shared {
  Table<FluentsNode> fl;
  Table<StateNode> st;
};
Shared& shared() {
  static Shared* t = new Shared;  // never destroyed: states live until exit
  return *t;
}

// A worker thread's private states (see ast::private_begin).
thread_local Shared* tl_private = nullptr;

template <class N, class Match>
const N* intern_in(Table<N> Shared::*which, N&& n, Match&& match) {
  Table<N>& sh = shared().*which;
  if (Shared* pv = tl_private) {
    if (const N* f = sh.store.set.find(n.hash, match)) return f;  // frozen: no lock
    Table<N>& t = pv->*which;
    if (const N* f = t.store.set.find(n.hash, match)) return f;
    N* slot = t.store.alloc(std::move(n));
    slot->id = ++t.next_id;
    if (t.gen.track(slot->id)) t.store.young.push_back(slot);
    t.store.set.insert(slot->hash, slot);
    return slot;
  }
  // Threads work in private generations (above); the shared table is only
  // written by the main thread, while no private generation exists.
  if (const N* f = sh.store.set.find(n.hash, match)) return f;
  if (ast::shared_frozen()) {
    // A thread without a private generation changing the frozen table: a bug.
    std::fprintf(stderr, "pgolog: internal error: a state was created outside the workers' private generations\n");
    std::abort();
  }
  N* slot = sh.store.alloc(std::move(n));
  slot->id = ++sh.next_id;
  if (sh.gen.track(slot->id)) sh.store.young.push_back(slot);
  sh.store.set.insert(slot->hash, slot);
  return slot;
}

Fluents intern_fluents(std::vector<std::pair<T, T>>&& kv) {
  FluentsNode n;
  n.kv = std::move(kv);
  size_t h = 0x51ed27;
  for (auto& [k, v] : n.kv) h = mix(mix(h, k->id), v->id);
  n.hash = support::fmix64(h);
  return intern_in(&Shared::fl, std::move(n),
                   [&](const FluentsNode* x) { return x->hash == n.hash && x->kv == n.kv; });
}

// intern_fluents of a copy of kv, made only when no equal fluent part
// exists (the hit path allocates nothing).
Fluents intern_fluents_of(const std::vector<std::pair<T, T>>& kv) {
  size_t h = 0x51ed27;
  for (auto& [k, v] : kv) h = mix(mix(h, k->id), v->id);
  h = support::fmix64(h);
  auto match = [&](const FluentsNode* x) { return x->hash == h && x->kv == kv; };
  if (const FluentsNode* f = shared().fl.store.set.find(h, match)) return f;
  if (Shared* pv = tl_private)
    if (const FluentsNode* f = pv->fl.store.set.find(h, match)) return f;
  return intern_fluents(std::vector<std::pair<T, T>>(kv));
}

State intern_state(Fluents f, const Num& start) {
  StateNode n;
  n.start = start;
  n.fl = f;
  n.hash = support::fmix64(mix(start.hash(), f->id));
  return intern_in(&Shared::st, std::move(n), [&](const StateNode* x) {
    return x->hash == n.hash && x->fl == f && x->start.identical(start);
  });
}

bool key_less(const std::pair<T, T>& a, const std::pair<T, T>& b) { return a.first->id < b.first->id; }

}  // namespace

State state_at(Fluents f, const Num& t) { return intern_state(f, t); }

State make_state(const domain::Domain& d, Num start, std::vector<std::pair<T, T>> kv) {
  std::stable_sort(kv.begin(), kv.end(), key_less);
  // Keep the last of equal keys, drop defaults.
  std::vector<std::pair<T, T>> out;
  for (size_t i = 0; i < kv.size(); ++i) {
    if (i + 1 < kv.size() && kv[i + 1].first == kv[i].first) continue;
    T def = d.default_value(kv[i].first);
    if (kv[i].second == def) continue;
    if (def->is_num() && kv[i].second->is_num() && def->num == kv[i].second->num) continue;
    out.push_back(kv[i]);
  }
  return intern_state(intern_fluents(std::move(out)), start);
}

namespace {
T lookup(const domain::Domain& d, Fluents f, T key) {
  const auto& kv = f->kv;
  auto it = std::lower_bound(kv.begin(), kv.end(), std::pair<T, T>{key, nullptr}, key_less);
  if (it != kv.end() && it->first == key) return it->second;
  return d.default_value(key);
}
bool is_default_value(const domain::Domain& d, const std::pair<T, T>& e) {
  T def = d.default_value(e.first);
  if (e.second == def) return true;
  return def->is_num() && e.second->is_num() && def->num == e.second->num;
}
}  // namespace

T value_in(const domain::Domain& d, Fluents f, T key) { return lookup(d, f, key); }

T value_of(const domain::Domain& d, State s, T key) {
  T v = lookup(d, s->fl, key);
  if (ReadLog* log = tl_read_log) [[unlikely]]
    log->reads.push_back({s, key, v});
  return v;
}

namespace {
// The (sorted, default-free) entries kv with the updates up (sorted by key,
// one per key) applied, into out: an update to the default removes its key.
void merge_updates(const domain::Domain& d, const std::vector<std::pair<T, T>>& kv,
                   const std::vector<std::pair<T, T>>& up, std::vector<std::pair<T, T>>& out) {
  out.clear();
  out.reserve(kv.size() + up.size());
  size_t i = 0, j = 0;
  while (i < kv.size() || j < up.size()) {
    if (j == up.size() || (i < kv.size() && kv[i].first->id < up[j].first->id)) {
      out.push_back(kv[i++]);
    } else {
      if (i < kv.size() && kv[i].first == up[j].first) ++i;  // replaced
      if (!is_default_value(d, up[j])) out.push_back(up[j]);
      ++j;
    }
  }
}
}  // namespace

Fluents fluents_with(const domain::Domain& d, Fluents f, const std::vector<std::pair<T, T>>& delta) {
  if (delta.empty()) return f;
  static thread_local std::vector<std::pair<T, T>> out;
  merge_updates(d, f->kv, delta, out);
  if (out == f->kv) return f;
  return intern_fluents_of(out);
}

void fluents_delta(const domain::Domain& d, Fluents from, Fluents to, std::vector<std::pair<T, T>>& out) {
  out.clear();
  const auto &a = from->kv, &b = to->kv;
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first->id < b[j].first->id)) {
      out.push_back({a[i].first, d.default_value(a[i].first)});  // gone from `to`: its default
      ++i;
    } else if (i == a.size() || b[j].first->id < a[i].first->id) {
      out.push_back(b[j++]);
    } else {
      if (a[i].second != b[j].second) out.push_back(b[j]);
      ++i, ++j;
    }
  }
}

State with_start(State s, Num t) {
  if (s->start.identical(t)) return s;
  return intern_state(s->fl, t);
}

State with_updates(const domain::Domain& d, State s, const std::vector<std::pair<T, T>>& updates) {
  if (updates.empty()) return s;
  // The updates sorted by key, the last of equal keys winning; then merged
  // into the (sorted, default-free) entries of s in one pass. Only updated
  // entries can become defaults.
  // Scratch vectors of this thread (the hit path allocates nothing).
  static thread_local std::vector<std::pair<T, T>> up, out;
  up.assign(updates.begin(), updates.end());
  std::stable_sort(up.begin(), up.end(), key_less);
  size_t k = 0;
  for (size_t i = 0; i < up.size(); ++i) {
    if (i + 1 < up.size() && up[i + 1].first == up[i].first) continue;
    up[k++] = up[i];
  }
  up.resize(k);
  if (ReadLog* log = tl_read_log) [[unlikely]]
    for (auto& u : up) log->reads.push_back({s, u.first, lookup(d, s->fl, u.first)});
  const auto& kv = s->fl->kv;
  merge_updates(d, kv, up, out);
  if (out == kv) return s;
  return intern_state(intern_fluents_of(out), s->start);
}

size_t interned_states() {
  Shared& sh = shared();
  size_t n = sh.st.next_id - sh.st.gen.collected;
  if (Shared* pv = tl_private) return n + pv->st.store.set.size();
  return n;
}

void private_begin() {
  if (tl_private) return;
  tl_private = new Shared;
  tl_private->fl.next_id = shared().fl.next_id;
  tl_private->st.next_id = shared().st.next_id;
}

void private_end() {
  delete tl_private;
  tl_private = nullptr;
}

namespace state_gc {
namespace {
Shared& tables() { return tl_private ? *tl_private : shared(); }
}  // namespace

bool open() {
  Shared& t = tables();
  if (t.st.gen.is_open()) return false;
  t.fl.gen.open(t.fl.next_id);
  t.st.gen.open(t.st.next_id);
  return true;
}

void close() {
  Shared& t = tables();
  t.fl.gen.close();
  t.st.gen.close();
  t.fl.store.young.clear();
  t.st.store.young.clear();
}

size_t young_count() {
  Shared& t = tables();
  return t.st.gen.young + t.fl.gen.young;
}

void mark(State s) {
  Shared& t = tables();
  if (s->id < t.st.gen.young_from || s->marked) return;
  s->marked = true;
  mark(s->fl);
}

void mark(Fluents f) {
  Shared& t = tables();
  if (f->id < t.fl.gen.young_from || f->marked) return;
  f->marked = true;
  for (auto& [k, v] : f->kv) {
    ast::gc::mark(k);
    ast::gc::mark(v);
  }
}

bool dead(State s) { return tables().st.gen.young_id(s->id) && !s->marked; }

void mark_from(const Num& t) {
  for (const StateNode* s : tables().st.store.young)
    if (!(s->start < t)) mark(s);
}

size_t sweep() {
  Shared& t = tables();
  if (!t.st.gen.is_open()) return 0;
  size_t freed = t.st.store.sweep(t.st.gen.young_from);
  t.st.gen.freed(freed);
  size_t ffreed = t.fl.store.sweep(t.fl.gen.young_from);
  t.fl.gen.freed(ffreed);
  return freed + ffreed;
}

}  // namespace state_gc

}  // namespace pg::semantics

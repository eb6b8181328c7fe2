#include "ast/term.hpp"

#include "support/flat_set.hpp"
#include "support/generation.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <stdexcept>
#include <unordered_set>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
// Freed nodes are poisoned so that a use of a collected term is reported.
#define PG_POISON(p, n) ASAN_POISON_MEMORY_REGION((p), (n))
#define PG_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION((p), (n))
#else
#define PG_POISON(p, n) ((void)(p), (void)(n))
#define PG_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace pg::ast {
namespace {

// Names are appended under a lock and read without one: they live in
// fixed chunks that never move. The chunk pointers are a zero-initialised
// static (.bss: no page is touched until used) and a chunk's strings are
// constructed one by one as names arrive (start-up touches a page of names,
// not a whole chunk).
constexpr size_t kChunk = 4096, kMaxChunks = 4096;
constinit std::atomic<std::string*> sym_chunks[kMaxChunks] = {};
struct SymTable {
  std::mutex m;
  std::unordered_map<std::string, Sym> ids;
  size_t count = 0;
};
SymTable& symtab() {
  static SymTable* t = new SymTable;
  return *t;
}

size_t mix(size_t h, size_t v) { return h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2)); }

struct Key {
  Kind kind;
  Sym name;
  const Num* num;
  std::span<const T> args;
  uint32_t occ;
  size_t hash;
};

size_t key_hash(Kind k, Sym name, const Num* num, std::span<const T> args, uint32_t occ) {
  size_t h = mix(static_cast<size_t>(k) * 31 + 7, name);
  if (num) h = mix(h, num->hash());
  for (T a : args) h = mix(h, a->id);
  if (occ) h = mix(h, occ);
  return support::fmix64(h);
}

bool node_matches(const Node* n, const Key& k) {
  if (n->kind != k.kind || n->name != k.name || n->arity != k.args.size() || n->occ != k.occ) return false;
  if (k.num && !n->num.identical(*k.num)) return false;
  for (size_t i = 0; i < k.args.size(); ++i)
    if (n->args_[i] != k.args[i]) return false;
  return true;
}

// Bump allocation of argument arrays (terms live as long as the process).
struct ArgArena {
  std::vector<std::unique_ptr<T[]>> blocks;
  size_t used = 0, cap = 0;
  T* alloc(size_t n) {
    if (used + n > cap) {
      // Blocks double from 64 slots to 4096: a shard that holds a few terms
      // (most of them, at start-up) touches a fraction of a page, not 32 KiB.
      cap = std::max<size_t>(n, blocks.empty() ? 64 : std::min<size_t>(cap * 2, 4096));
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

  Node* alloc(Kind kind, Sym name, const Num* num, std::span<const T> a, uint32_t occ, size_t hash, uint64_t id) {
    Node* slot;
    if (!free_nodes.empty()) {
      slot = free_nodes.back();
      free_nodes.pop_back();
      PG_UNPOISON(slot, sizeof(Node));
      *slot = Node{};
    } else {
      slot = &nodes.emplace_back();
    }
    Node& n = *slot;
    n.kind = kind;
    n.name = name;
    n.occ = occ;
    if (num) n.num = *num;
    n.arity = static_cast<uint32_t>(a.size());
    n.hash = hash;
    n.id = id;
    n.ground = kind != Kind::Var;
    n.depth = 1;
    if (!a.empty()) {
      T* block;
      if (a.size() <= kFreeArity && !free_args[a.size()].empty()) {
        block = free_args[a.size()].back();
        free_args[a.size()].pop_back();
        PG_UNPOISON(block, a.size() * sizeof(T));
      } else {
        block = args.alloc(a.size());
      }
      for (size_t i = 0; i < a.size(); ++i) {
        block[i] = a[i];
        n.ground = n.ground && a[i]->ground;
        n.depth = std::max(n.depth, a[i]->depth + 1);
      }
      n.args_ = block;
    } else {
      n.args_ = nullptr;
    }
    return slot;
  }

  // Frees the young nodes (id >= from) that are not marked; clears marks.
  size_t sweep(uint64_t from) {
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

  // The deque destroys every node, freed ones too (Num has a destructor).
  ~Store() {
    for (Node* n : free_nodes) PG_UNPOISON(n, sizeof(Node));
  }
};

// The shared intern table is split into shards by hash so that threads
// (when enabled) rarely wait for each other. (8, not 64: each shard costs
// start-up a few allocations and pages, and threads no longer share it.)
constexpr size_t kShards = 8;
struct Shard {
  std::mutex m;
  Store store;
};
using Gen = support::Generation;
struct Table {
  Shard shards[kShards];
  std::atomic<uint64_t> next_id{0};
  std::mutex loc_m;
  std::unordered_map<const Node*, support::Loc> locs;
  Gen gen;
  std::atomic<int> privates{0};  // worker threads with a private generation
};
// Never destroyed: terms are referenced until the process ends.
Table& table() {
  static Table* t = new Table;
  return *t;
}

// A worker thread's private terms (see private_begin in term.hpp): looked up
// after the frozen shared table, never seen by other threads.
struct Private {
  Store store;
  uint64_t next_id = 0;
  Gen gen;
};
thread_local Private* tl_private = nullptr;

Op classify(Kind kind, Sym name, size_t arity);

T intern(Kind kind, Sym name, const Num* num, std::span<const T> args, uint32_t occ = 0) {
  Table& tb = table();
  Key k{kind, name, num, args, occ, key_hash(kind, name, num, args, occ)};
  auto match = [&](const Node* n) { return node_matches(n, k); };
  Shard& sh = tb.shards[k.hash >> 61];
  static_assert(kShards == 8, "the shard index is the hash's top 3 bits");
  if (Private* pv = tl_private) {
    // The shared table is frozen while private generations exist: no lock.
    if (const Node* found = sh.store.set.find(k.hash, match)) return found;
    if (const Node* found = pv->store.set.find(k.hash, match)) return found;
    Node* n = pv->store.alloc(kind, name, num, args, occ, k.hash, ++pv->next_id);
    n->op = classify(kind, name, args.size());
    if (pv->gen.track(n->id)) pv->store.young.push_back(n);
    pv->store.set.insert(n->hash, n);
    return n;
  }
  // Threads work in private generations (above); the shared table is only
  // written by the main thread, while no private generation exists.
  if (const Node* found = sh.store.set.find(k.hash, match)) return found;
  if (tb.privates.load(std::memory_order_relaxed) > 0) {
    // A thread without a private generation changing the frozen table: a bug.
    std::fprintf(stderr, "pgolog: internal error: a term was created outside the workers' private generations\n");
    std::abort();
  }
  Node* n = sh.store.alloc(kind, name, num, args, occ, k.hash, tb.next_id.fetch_add(1, std::memory_order_relaxed) + 1);
  n->op = classify(kind, name, args.size());
  if (tb.gen.track(n->id)) sh.store.young.push_back(n);
  sh.store.set.insert(n->hash, n);
  return n;
}

// A direct-mapped cache in front of the intern table for compounds of one or
// two arguments (cons cells, tests, comparisons: most of what the semantics
// builds and rebuilds). Cleared by a collection's sweep, which may reuse a
// cached node for another term.
struct SmallEntry {
  Sym name = 0;
  uint32_t arity = 0;
  T a0 = nullptr, a1 = nullptr;
  T node = nullptr;
};
// It starts at kSmallStart entries and is replaced by one of kSmallCache
// (empty) after 2 x kSmallStart misses: a short run (start-up) touches 5
// pages of it instead of 40.
constexpr size_t kSmallStart = 1 << 9, kSmallCache = 1 << 12;
thread_local std::unique_ptr<SmallEntry[]> small_cache;
thread_local size_t small_size = 0, small_misses = 0;
SmallEntry& small_slot(Sym f, T a0, T a1) {
  if (!small_cache) small_cache = std::make_unique<SmallEntry[]>(small_size = kSmallStart);
  uint64_t h = (reinterpret_cast<uintptr_t>(a0) >> 4) * 0x9e3779b97f4a7c15ull ^
               (reinterpret_cast<uintptr_t>(a1) >> 4) * 0xc2b2ae3d27d4eb4full ^ (uint64_t{f} << 32);
  return small_cache[(h ^ (h >> 29)) & (small_size - 1)];
}
// Counts a miss; true when the cache was just enlarged (entries taken from
// small_slot before are gone).
bool small_miss() {
  if (small_size == kSmallCache || ++small_misses < 2 * kSmallStart) return false;
  small_cache = std::make_unique<SmallEntry[]>(small_size = kSmallCache);
  return true;
}
void clear_small_cache() {
  if (small_cache) std::fill(small_cache.get(), small_cache.get() + small_size, SmallEntry{});
}

}  // namespace

Sym sym(std::string_view name) {
  SymTable& t = symtab();
  std::lock_guard<std::mutex> g(t.m);
  auto it = t.ids.find(std::string(name));
  if (it != t.ids.end()) return it->second;
  size_t id = t.count;
  if (id / kChunk >= kMaxChunks) throw std::length_error("too many distinct names");
  if (id % kChunk == 0)  // raw storage, never freed (names live until exit)
    sym_chunks[id / kChunk].store(static_cast<std::string*>(::operator new(kChunk * sizeof(std::string))),
                                  std::memory_order_release);
  new (sym_chunks[id / kChunk].load(std::memory_order_relaxed) + id % kChunk) std::string(name);
  ++t.count;
  t.ids.emplace(std::string(name), static_cast<Sym>(id));
  return static_cast<Sym>(id);
}

const std::string& sym_name(Sym s) {
  return sym_chunks[s / kChunk].load(std::memory_order_acquire)[s % kChunk];
}

const Names& names() {
  static const Names n = [] {
    Names r{};
    r.nil = sym("nil");
    r.cons = sym(".");
    r.true_ = sym("true");
    r.false_ = sym("false");
    r.start = sym("start");
    r.reg = sym("reg");
    r.fork = sym("fork");
    r.question = sym("?");
    r.colon = sym(":");
    r.assign = sym(":=");
    r.send = sym("send");
    r.reply = sym("reply");
    r.tupdate = sym("tUpdate");
    r.tosshead = sym("tossHead");
    r.tosstail = sym("tossTail");
    r.set = sym("set");
    r.clip = sym("clip");
    r.assign_act = sym("assign");
    r.main = sym("main");
    r.kernel = sym("kernelProc");
    r.kernel_dispatch = sym("$kernelDispatch");
    r.bel = sym("bel");
    r.btest = sym("btest");
    r.some = sym("some");
    r.all = sym("all");
    r.withpol = sym("withPol");
    r.solving = sym("$solving");
    r.closed_loop = sym("$closedLoop");
    return r;
  }();
  static bool terms_done = false;
  static Names full = n;
  if (!terms_done) {
    terms_done = true;
    full.t_nil = atom(n.nil);
    full.t_true = atom(n.true_);
    full.t_false = atom(n.false_);
    full.t_start = atom(n.start);
    full.t_tosshead = atom(n.tosshead);
    full.t_tosstail = atom(n.tosstail);
  }
  return full;
}

namespace {
Op classify(Kind kind, Sym name, size_t arity) {
  if (kind != Kind::Atom && kind != Kind::Compound) return Op::User;
  const std::string& s = sym_name(name);
  if (kind == Kind::Atom) {
    if (s == "nil") return Op::Nil;
    if (s == "true") return Op::True;
    if (s == "false") return Op::False;
    if (s == "start") return Op::Start;
    if (s == "tossHead") return Op::TossHead;
    if (s == "tossTail") return Op::TossTail;
    return Op::User;
  }
  switch (arity) {
    case 1:
      if (s == "?") return Op::Test;
      if (s == "neg" || s == "not") return Op::Neg;
      if (s == "-") return Op::Minus;
      if (s == "print") return Op::Print;
      if (s == "bel") return Op::Bel;
      if (s == "reg") return Op::Reg;
      if (s == "tUpdate") return Op::TUpdate;
      if (s == "set") return Op::SetF;
      if (s == "clip") return Op::ClipF;
      if (s == "ndet") return Op::Ndet;
      break;
    case 2:
      if (s == ".") return Op::Cons;
      if (s == "if") return Op::If;
      if (s == "while") return Op::While;
      if (s == "prob") return Op::Prob;
      if (s == "withPol" || s == "$closedLoop") return Op::WithPol;  // $closedLoop(World, Controller): closed_loop.hpp
      if (s == "conc") return Op::Conc;
      if (s == "let") return Op::Let;
      if (s == "foreach") return Op::Foreach;
      if (s == "&" || s == "and") return Op::And;
      if (s == "v" || s == "or") return Op::Or;
      if (s == "=>") return Op::Implies;
      if (s == "<=>") return Op::Equiv;
      if (s == "=") return Op::Eq;
      if (s == "\\=" || s == "!=") return Op::Neq;
      if (s == "<") return Op::Lt;
      if (s == "=<" || s == "<=") return Op::Le;
      if (s == ">") return Op::Gt;
      if (s == ">=") return Op::Ge;
      if (s == "some") return Op::Some;
      if (s == "all") return Op::All;
      if (s == "btest") return Op::BTest;
      if (s == "+") return Op::Add;
      if (s == "-") return Op::Sub;
      if (s == "*") return Op::Mul;
      if (s == "/") return Op::Div;
      if (s == ":") return Op::Colon;
      if (s == ":=") return Op::Assign;
      if (s == "send") return Op::Send;
      if (s == "reply") return Op::Reply;
      if (s == "assign") return Op::AssignF;
      if (s == "ndet") return Op::Ndet;
      if (s == "pickBest") return Op::PickBest;
      break;
    case 3:
      if (s == "if") return Op::If;
      if (s == "prob") return Op::Prob;
      if (s == "solve") return Op::Solve;
      if (s == "$solving") return Op::Solving;
      break;
    default:
      break;
  }
  if (arity >= 2 && (s == "and")) return Op::And;
  if (arity >= 2 && (s == "or")) return Op::Or;
  return Op::User;
}
}  // namespace

T atom(Sym s) { return intern(Kind::Atom, s, nullptr, {}); }
T compound_at(Sym f, std::span<const T> args, uint32_t occ) {
  if (occ == 0) return compound(f, args);
  return intern(Kind::Compound, f, nullptr, args, occ);
}
T atom(std::string_view s) { return atom(sym(s)); }
T var(Sym s) { return intern(Kind::Var, s, nullptr, {}); }
T number(const Num& n) { return intern(Kind::Number, 0, &n, {}); }
T string(std::string_view s) { return intern(Kind::String, sym(s), nullptr, {}); }
T compound(Sym f, std::span<const T> args) {
  if (args.empty()) return atom(f);
  if (args.size() <= 2) {
    T a1 = args.size() == 2 ? args[1] : nullptr;
    SmallEntry& e = small_slot(f, args[0], a1);
    if (e.node && e.name == f && e.arity == args.size() && e.a0 == args[0] && e.a1 == a1) return e.node;
    T n = intern(Kind::Compound, f, nullptr, args);
    if (small_miss()) return n;
    e = SmallEntry{f, static_cast<uint32_t>(args.size()), args[0], a1, n};
    return n;
  }
  return intern(Kind::Compound, f, nullptr, args);
}
T compound(std::string_view f, std::initializer_list<T> args) {
  return compound(sym(f), std::span<const T>(args.begin(), args.size()));
}

T compound(Sym f, std::initializer_list<T> args) {
  return compound(f, std::span<const T>(args.begin(), args.size()));
}

T list(std::span<const T> elems) {
  T r = names().t_nil;
  Sym cons = names().cons;
  for (size_t i = elems.size(); i-- > 0;) {
    T a[2] = {elems[i], r};
    r = compound(cons, a);
  }
  return r;
}

bool list_elems(T t, std::vector<T>& out) {
  const Names& n = names();
  while (t->op == Op::Cons) {
    out.push_back(t->arg(0));
    t = t->arg(1);
  }
  return t->is_atom(n.nil);
}

size_t interned_count() {
  size_t shared = table().next_id.load() - table().gen.collected;
  if (Private* pv = tl_private) return shared + pv->store.set.size();
  return shared;
}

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

support::Loc loc_of(T t) {
  Table& tb = table();
  auto it = tb.locs.find(t);
  return it == tb.locs.end() ? support::Loc{} : it->second;
}

void set_loc(T t, support::Loc loc) {
  if (!loc.known()) return;
  Table& tb = table();
  tb.locs.emplace(t, loc);
}

}  // namespace pg::ast

// Interning: the hash-consing table, the constructors of terms, the
// classification of functors into ops (Node::op) and the frequently used
// names. Storage is shared with collection (term_table.hpp).
#include "ast/term.hpp"
#include "ast/term_table.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace pg::ast {
namespace detail {

Node* Store::alloc(Kind kind, Sym name, const Num* num, std::span<const T> a, uint32_t occ, size_t hash, uint64_t id) {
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

Table& table() {
  static Table* t = new Table;
  return *t;
}

constinit thread_local Private* tl_private = nullptr;

}  // namespace detail

using namespace detail;

namespace {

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

Op classify(Kind kind, Sym name, size_t arity);

T intern(Kind kind, Sym name, const Num* num, std::span<const T> args, uint32_t occ = 0) {
  Table& tb = table();
  Key k{kind, name, num, args, occ, key_hash(kind, name, num, args, occ)};
  auto match = [&](const Node* n) { return node_matches(n, k); };
  Shard& sh = tb.shards[k.hash >> kShardShift];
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

}  // namespace

void detail::clear_small_cache() {
  if (small_cache) std::fill(small_cache.get(), small_cache.get() + small_size, SmallEntry{});
}

std::atomic<const Names*> detail::names_ready{nullptr};

const Names& detail::names_slow() {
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
    names_ready.store(&full, std::memory_order_release);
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

}  // namespace pg::ast

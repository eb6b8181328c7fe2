// Core terms: immutable, hash-consed (interned) Prolog-style terms. Programs,
// formulas, values and states' keys are all terms. Two equal terms are the
// same pointer, so remaining programs compare and hash in O(1).
//
// One concept per file: names in term_symbols.cpp, the intern table and the
// constructors in term_interning.cpp, collection and private generations in
// term_collection.cpp, source locations in term_locations.cpp (the storage
// that interning and collection share: term_table.hpp, internal).
#pragma once
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "support/num.hpp"
#include "support/source.hpp"

namespace pg::ast {

using support::Num;
using Sym = uint32_t;

// Interns a name; equal names give equal ids. Thread-safe (ast/term_symbols.cpp).
Sym sym(std::string_view name);
// The text of an interned name.
const std::string& sym_name(Sym s);

enum class Kind : uint8_t { Atom, Var, Number, String, Compound };

// What a functor/arity means to the interpreter; User for everything that the
// domain defines (fluents, actions, procedures, constants).
enum class Op : uint8_t {
  User,
  // programs
  Nil, Cons, Test, If, While, Prob, WithPol, Conc, Let, Foreach, Print,
  // decision-theoretic choice (LANGUAGE.md §8): solve(P, H, U); the running
  // solve '$solving'(P, HorizonEnd, U); the choice points ndet and pickBest
  Solve, Solving, Ndet, PickBest,
  // formulas
  True, False, And, Or, Neg, Implies, Equiv, Eq, Neq, Lt, Le, Gt, Ge, Some, All, Bel, BTest,
  // arithmetic
  Add, Sub, Mul, Div, Minus,
  // pairs
  Colon, Assign,
  // built-in fluents
  Start, Reg,
  // built-in actions
  Send, Reply, TUpdate, TossHead, TossTail, SetF, ClipF, AssignF,
};

// Connectives, comparisons, quantifiers and btest: the operators whose value
// is a truth value (true/false are atoms and not included).
inline bool is_formula_op(Op op) {
  switch (op) {
    case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge:
    case Op::Some: case Op::All: case Op::BTest:
      return true;
    case Op::User:
    case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While: case Op::Prob: case Op::WithPol:
    case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest:
    case Op::True: case Op::False: case Op::Bel:
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus:
    case Op::Colon: case Op::Assign:
    case Op::Start: case Op::Reg:
    case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead: case Op::TossTail:
    case Op::SetF: case Op::ClipF: case Op::AssignF:
      return false;
  }
  return false;
}

struct Node;
using T = const Node*;

struct Node {
  Kind kind;
  Op op;
  bool ground;        // no variables inside
  mutable bool marked = false;  // reachable, during a collection (gc::mark)
  uint32_t arity;     // number of args (0 for non-compounds)
  uint32_t depth;     // 1 for leaves
  Sym name;           // atom / functor / variable name, string contents
  uint32_t occ = 0;   // a program statement's source occurrence (ast/occurrence.hpp); 0 for others
  uint64_t id;        // creation order (64 bits: never wraps); a stable total order on live terms
  Num num;            // for numbers
  size_t hash;
  const T* args_;     // arity entries

  std::span<const T> args() const { return {args_, arity}; }
  T arg(size_t i) const { return args_[i]; }
  bool is_atom() const { return kind == Kind::Atom; }
  bool is_atom(Sym s) const { return kind == Kind::Atom && name == s; }
  bool is_var() const { return kind == Kind::Var; }
  bool is_num() const { return kind == Kind::Number; }
  bool is_compound() const { return kind == Kind::Compound; }
  bool is(Sym functor, uint32_t n) const { return (kind == Kind::Compound || (kind == Kind::Atom && n == 0)) && name == functor && arity == n; }
};

// Scratch space for the arguments of a term being rebuilt: inline for up to
// eight, on the heap beyond.
class ArgBuf {
 public:
  explicit ArgBuf(size_t n) : p_(n <= 8 ? inline_ : (heap_.resize(n), heap_.data())) {}
  T& operator[](size_t i) { return p_[i]; }
  T* data() { return p_; }

 private:
  T inline_[8];
  std::vector<T> heap_;
  T* p_;
};

// Constructors (interning).
T atom(Sym s);
T atom(std::string_view s);
T var(Sym s);
T number(const Num& n);
T string(std::string_view s);
T compound(Sym f, std::span<const T> args);
// The compound f(args) of source occurrence `occ` (a statement: equal
// statements at two places in the source are two terms; 0: an ordinary term).
T compound_at(Sym f, std::span<const T> args, uint32_t occ);
T compound(std::string_view f, std::initializer_list<T> args);
T compound(Sym f, std::initializer_list<T> args);
// A proper list [a, b, c] as cons cells '.'(a, '.'(b, ...)) ending in nil.
T list(std::span<const T> elems);
// Elements of a proper list (nil gives none); false when `t` is not a list.
bool list_elems(T t, std::vector<T>& out);

// Frequently used terms and names.
struct Names {
  Sym nil, cons, true_, false_, start, reg, fork, question, colon, assign;
  Sym send, reply, tupdate, tosshead, tosstail, set, clip, assign_act;
  Sym main, kernel, kernel_dispatch, bel, btest, some, all, withpol, solving, closed_loop;
  T t_nil, t_true, t_false, t_start, t_tosshead, t_tosstail;
};
namespace detail {
// Set once names() is complete (the interning of its terms may ask for it before).
extern std::atomic<const Names*> names_ready;
const Names& names_slow();
}  // namespace detail
// Inline, one load once set: the engine reads it at nearly every step.
inline const Names& names() {
  if (const Names* n = detail::names_ready.load(std::memory_order_acquire)) return *n;
  return detail::names_slow();
}

// Number of live interned nodes: created minus collected (for --stats).
size_t interned_count();  
// Collection of terms that are no longer used (single-threaded drivers only).
// Terms interned while a collection scope is open are "young"; a young term
// is only ever referenced by younger terms and by the driver's own roots, so
// a sweep may free every young term the driver did not mark. Old terms (the
// domain, the parsed program, everything created before the scope) are never
// freed. A freed term's slot is reused for a new term with a new id.
namespace gc {
// Opens a scope; false (and nothing happens) when one is already open.
// close() makes the remaining young terms permanent.
bool open();
void close();
bool is_open();
// Young terms interned since the scope opened (live and dead).
size_t young_count();
// Marks t and the young terms inside it as reachable.
void mark(T t);
// Young and not marked (meaningful between marking and sweep()).
bool dead(T t);
// Frees the young terms that were not marked and clears the marks; returns
// how many were freed.
size_t sweep();
// Number of terms freed by sweeps so far (for --stats).
size_t collected_count();
}  // namespace gc

// Private generations for worker threads. Between private_begin() and
// private_end() the calling thread interns new terms into a table of its own
// (no locks, no other thread sees them); the shared table is frozen: every
// thread that creates terms meanwhile must have a private generation. The
// gc:: functions then act on the thread's private terms. private_end()
// frees them all: no private term may outlive it (drivers hand back only
// numbers and strings).
void private_begin();
void private_end();
bool in_private();
// Whether some thread has a private generation (the shared tables are frozen).
bool shared_frozen();

// Source location where a term was first read (unknown for computed terms).
support::Loc loc_of(T t);
void set_loc(T t, support::Loc loc);  // keeps the first one recorded

}  // namespace pg::ast

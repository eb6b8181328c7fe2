// The pGOLOG semantics of LANGUAGE.md section 4: formula evaluation, Final,
// Poss, action effects, exact wake times and the scheduler's turn(δ, s).
// One Engine per thread (it keeps caches of expansions).
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "ast/subst.hpp"
#include "ast/term.hpp"
#include "domain/domain.hpp"
#include "semantics/state.hpp"

namespace pg::semantics {

using ast::Op;

// A mistake in the user's program found while running it (unbound variable,
// arithmetic on a non-number, probability outside [0,1], no earliest wake
// time, runaway recursion). Caught by the drivers and reported as a diagnostic.
struct RuntimeError {
  support::Loc loc;
  std::string message;
};

// Access to a belief state for bel(F) / btest(F, P).
class BeliefView {
 public:
  virtual ~BeliefView() = default;
  // The normalised weight of the configurations where F holds.
  virtual Num bel(T formula) const = 0;
};

enum class TurnKind { Done, Silent, Step, Wait, Choice };

// A number linear in the configuration's own time `now`: c * now + k. In
// relative mode (docs/architecture.md, "Relative time") `start` is {1, 0},
// and a time computed from it stays relative in the remaining program as the
// term '$now'(k); everything else is {0, value}. Both parts are exact.
struct TNum {
  Num c, k;
};

// The times `now` for which a resolution computed in relative mode is the
// same (every comparison, wake time and value it depended on): the interval
// from lo to hi (strict or not), or only the time it was computed at.
struct Validity {
  bool point = false;
  Num lo, hi;
  bool lo_strict = false, hi_strict = false;
  bool contains(const Num& now) const;
  // Narrows this interval to its intersection with o.
  void intersect(const Validity& o);
};

// Thrown in relative mode where a construct needs the absolute time in a way
// that relative programs cannot follow (tUpdate moves the clock during a
// step); the stepper then resolves the configuration in absolute mode.
struct RelativeFallback {};

struct Branch {
  Num p;
  T prog = nullptr;
  State s = nullptr;
  T action = nullptr;  // the ground primitive action executed; nullptr for a test
};

struct Turn {
  TurnKind kind = TurnKind::Done;
  T prog = nullptr;  // Silent: the new program
  Branch br[2];
  int n = 0;                 // Step: number of branches (1 or 2)
  std::optional<Num> wake;   // Wait: least wake time; nullopt = never
  Num wake_c;                // Wait, relative mode: wake = wake_c * now + (wake - wake_c * now); 1 for a relative wake
  T printed = nullptr;       // Silent: a finished head that was dropped and has print(T)s in it (see prints_of)
  T entered = nullptr;       // Silent: a solve began; its running form '$solving'(P, HorizonEnd, U)
  // Step, Choice: the outermost withPol/conc's second component moved (its
  // first one waited); the closed loop tells the controller from the world by it.
  bool second = false;
  // Choice (a choice point of LANGUAGE.md §8, decided by the driver): for each
  // option the whole program with the option in place of the choice point,
  // and its label (ndet: the option; pickBest: the element); the choice
  // point. The innermost enclosing solve sets `solving` (its own program
  // after each option) and `solving_at` (its program before the choice).
  std::vector<T> options, labels, solving;
  T choice = nullptr, solving_at = nullptr;
};

class Engine {
 public:
  explicit Engine(const domain::Domain& d) : d_(d) {}
  const domain::Domain& domain() const { return d_; }

  // The belief used by bel/btest (nullptr: bel is an error).
  void set_belief(const BeliefView* b) { belief_ = b; }
  const BeliefView* belief() const { return belief_; }

  // Values and formulas in state s.
  T value(T t, State s);
  // value(), but a time computed from `start` stays relative in relative
  // mode (for let bindings, which put it into the remaining program).
  T value_rel(T t, State s);
  bool holds(T f, State s);
  Num number_value(T t, State s);

  // Final(δ, s).
  bool final(T prog, State s);
  // The print(T) terms that control passes in a final program (a finished
  // head being dropped): those on the path that makes it final, in order.
  void prints_of(T prog, State s, std::vector<T>& out);
  // turn(δ, s) of LANGUAGE.md §4.
  Turn turn(T prog, State s);

  // Ground form of action term `a` in s (arguments evaluated).
  T ground_action(T a, State s);
  bool poss(T ground, State s);
  // do(a, s) for a ground action.
  State apply(T ground, State s);
  bool is_action(T t) const;
  bool is_reply(T ground) const { return ground && ground->op == Op::Reply; }

  // Earliest time > now at which f holds (f false now); nullopt = never.
  // `coef`: set to the wake time's coefficient of now (relative mode).
  std::optional<Num> wake(T f, State s, Num* coef = nullptr);

  // Relative mode (docs/architecture.md, "Relative time"): `start` is a time
  // relative to the configuration's own, '$now'(k), so that a program that
  // comes back to the same point at a later time is the same term.
  void set_relative(bool on) { rel_ = on; }
  bool relative() const { return rel_; }
  // Starts recording the validity of what is computed next, at time now.
  void begin_validity(const Num& now);
  const Validity& validity() const { return valid_; }
  // Marks what is being computed as valid at this time only.
  void depends_on_now() { valid_.point = true; }
  // Keeps the validity within twice the magnitude of the time it is computed
  // at (+ 2): where a double-mode bound needs the largest time it covers.
  void cap_validity();
  // Whether t is a relative time '$now'(k).
  bool is_now(T t) const { return t->kind == ast::Kind::Compound && t->name == now_sym_ && t->arity == 1; }
  // The term '$now'(k).
  T now_term(const Num& k);
  // prog with every '$now'(k) replaced by '$now'(k - delta) (a jump by delta).
  T shift(T prog, const Num& delta);
  // prog with every '$now'(k) replaced by the number now + k, arithmetic on
  // numbers folded as substitution folds it: the program the absolute
  // engine has at this point.
  T absolute(T prog, const Num& now);

  // Expansion of a procedure call (cached).
  T expand_call(T call);

  // Initial state from the `initially` clauses: every combination, weighted.
  // More than `max` combinations is a RuntimeError at the initially clause.
  std::vector<std::pair<Num, State>> initial_states(std::optional<uint64_t> max = std::nullopt);
  // One initial state drawn from the independent `initially` priors, with
  // `u01` giving uniform numbers in [0,1) (for sampling without enumerating
  // the product of the priors).
  State sample_initial_state(const std::function<double()>& u01);

  // The location for a "recurses more than ..." error at p.
  support::Loc recursion_loc(T p) const;
  // The location of a mistake at term `at`: where it was read inside the
  // statement being turned (the occurrence that is actually running, not an
  // equal term elsewhere), else where `at` was first read.
  support::Loc locate(T at) const;
  [[noreturn]] void fail(T at, const std::string& msg) const;

  // Drops cached expansions that mention terms a collection is about to free
  // (between marking and ast::gc::sweep()).
  void prune_dead();

 private:
  T value_at(T t, State s, const TNum* start);
  // value_at, a relative time made absolute (for states, actions, keys).
  T value_abs(T t, State s, const TNum* start);
  // The numeric value of t without interning intermediate numbers; false
  // when t is not a number (or an operation would fail: the caller then
  // takes the general path, which reports the mistake).
  bool eval_num(T t, State s, const TNum* start, Num& out);
  bool eval_tnum(T t, State s, const TNum* start, TNum& out);
  bool holds_at(T f, State s, const TNum* start);
  // Relative-time arithmetic (reltime.cpp): exact, or made absolute (and
  // valid at this time only) where a part would not be exact.
  TNum now_of(State s, const TNum* start) const;
  Num abs_of(const TNum& x, State s) const;
  TNum t_add(const TNum& a, const TNum& b, State s, bool sub);
  TNum t_mul(const TNum& a, const TNum& b, State s);
  bool t_div(const TNum& a, const TNum& b, State s, TNum& out);
  TNum t_neg(const TNum& a);
  T term_of(const TNum& x, State s);
  // compare_values (tolerant) or exact comparison of two numbers linear in
  // now, narrowing the validity to the times that give the same answer.
  int t_cmp(const TNum& a, const TNum& b, State s, bool tolerant);
  bool final_rec(T prog, State s, int depth);
  // not_final: the caller has found Final(prog, s) false already.
  void turn_rec(T prog, State s, int depth, bool not_final, Turn& out);
  // turn of solve(P, H, U) and of its running form '$solving'(P, HorizonEnd, U)
  // (P not final), and of a choice point (engine_solve.cpp).
  void turn_solve(T prog, State s, int depth, Turn& out);
  void turn_choice(T prog, State s, Turn& out);
  T fluent_key(T t, State s, const TNum* start);
  void collect_thresholds(T f, State s, std::vector<TNum>& out);
  bool linear(T e, State s, Num& a, TNum& b);
  void effects(T eff, State s, std::vector<std::pair<T, T>>& upd);

  // The domain's action declaration for (name, arity), through a small
  // direct-mapped cache (the domain does not change during an Engine's life).
  const domain::ActionDecl* action_of(ast::Sym name, uint32_t arity) const {
    uint64_t sig = domain::sig(name, arity);
    SigEntry& e = action_cache_[(sig * 0x9e3779b97f4a7c15ull) >> 58];
    if (e.sig != sig) {
      e.sig = sig;
      e.decl = d_.action(name, arity);
    }
    return e.decl;
  }
  struct SigEntry {
    uint64_t sig = ~uint64_t{0};
    const domain::ActionDecl* decl = nullptr;
  };
  mutable SigEntry action_cache_[64];

  // The statement (a term with a source occurrence) being turned or
  // evaluated, for locate(); restored when it is left.
  struct Context {
    Engine& e;
    T saved;
    Context(Engine& en, T p) : e(en), saved(en.ctx_) {
      if (p->occ) e.ctx_ = p;
    }
    ~Context() { e.ctx_ = saved; }
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
  };
  T ctx_ = nullptr;

  const domain::Domain& d_;
  const BeliefView* belief_ = nullptr;
  bool rel_ = false;
  Validity valid_;
  Num valid_now_;
  ast::Sym now_sym_ = ast::sym("$now");
  struct ShiftKey {
    T prog;
    Num delta;
    bool operator==(const ShiftKey& o) const { return prog == o.prog && delta.identical(o.delta); }
  };
  struct ShiftHash {
    size_t operator()(const ShiftKey& k) const { return std::hash<const void*>()(k.prog) ^ (k.delta.hash() * 31); }
  };
  std::unordered_map<ShiftKey, T, ShiftHash> shift_cache_;
  std::unordered_map<T, T> call_cache_;
  // Expansions of prelude procedures, per call and calling statement: their
  // statements are located at the user's call.
  std::map<std::pair<T, T>, T> prelude_cache_;
  std::unordered_map<T, T> foreach_cache_;
  // The instances of some/all(X : D, F) over a domain of the declarations,
  // per quantified formula (a query is evaluated in every final state of a
  // projection); the last one answered again without a probe.
  const std::vector<T>& quantifier_instances(T f, const std::vector<T>& elems);
  std::unordered_map<T, std::vector<T>> quant_cache_;
  T last_quant_ = nullptr;
  const std::vector<T>* last_instances_ = nullptr;
  int quant_depth_ = 0;  // quantifiers whose instances are being read
  std::vector<std::pair<T, T>> upd_;  // apply's effects, reused
};

}  // namespace pg::semantics

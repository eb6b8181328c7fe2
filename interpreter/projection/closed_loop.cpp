#include "projection/closed_loop.hpp"

#include <exception>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <unordered_set>

#include "ast/printer.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using semantics::TurnKind;
using support::Rational;

template <class W>
T ClosedStepper<W>::decide(belief::Belief<W> b, State s, const semantics::Turn& t, std::vector<uint32_t>& notes) {
  uint32_t id = solver().decide(b, s->start, t);
  notes.push_back(id);
  return t.options[solver().decision(id).best];
}

bool is_closed_program(T p) { return p->name == ast::names().closed_loop && p->arity == 2; }

T closed_program(T world, T controller) {
  return ast::compound(ast::names().closed_loop, {world, controller});
}

namespace {
// The closed-loop form of a configuration's program: a caller's
// withPol(World, Controller) becomes $closedLoop(World, Controller), and a
// controller whose world has ended is $closedLoop(nil, Controller).
T as_closed(T p) {
  if (is_closed_program(p)) return p;
  if (p->op == ast::Op::WithPol) return closed_program(p->arg(0), p->arg(1));
  return closed_program(ast::names().t_nil, p);
}
// The program after a step: once the world has ended (the engine's withPol
// rule drops it), the controller alone, wrapped again.
T rewrap(T p) { return is_closed_program(p) ? p : closed_program(ast::names().t_nil, p); }
}  // namespace

template <class W>
Resolution ClosedStepper<W>::resolve(const Config& c) {
  Resolution r;
  using Node = belief::BeliefNode<W>;
  const Node* b = static_cast<const Node*>(c.aux);
  const State s = c.s;
  T prog = as_closed(c.prog);
  belief::View<W> view(u_, b);
  const semantics::BeliefView* saved = e_.belief();
  struct Restore {
    semantics::Engine& e;
    const semantics::BeliefView* v;
    ~Restore() { e.set_belief(v); }
  } restore{e_, saved};
  auto failed = [&r](RuntimeError err) {
    r.kind = Resolution::Error;
    r.error = std::move(err);
    return r;
  };
  try {
    for (;;) {
      // The engine's own withPol rule: the world has priority; the
      // controller's bel/btest (and its prints) read its belief.
      e_.set_belief(&view);
      semantics::Walk w = semantics::walk(e_, prog, s);
      e_.set_belief(nullptr);
      r.printed.insert(r.printed.end(), w.printed.begin(), w.printed.end());
      for (T en : w.entered) r.notes.push_back(kEntryNote | solver().value(b, s->start, en));
      const T at = rewrap(w.prog);
      r.at = Config{at, s, b, c.steps};
      if (w.error) return failed(std::move(*w.error));
      const semantics::Turn& t = w.turn;
      // Who moved: the controller, unless the world (the first component of
      // $closedLoop) did.
      const bool by_controller = !is_closed_program(w.prog) || t.second;
      switch (t.kind) {
        case TurnKind::Done:
        case TurnKind::Silent:  // not returned by walk
          r.kind = Resolution::Final;
          return r;
        case TurnKind::Choice: {
          if (!by_controller)
            return failed(RuntimeError{ast::loc_of(t.choice), "the choice point '" + ast::show(t.choice).substr(0, 60) +
                                                                  "' is in a process model: only the controller's solve decides choices"});
          if (t.solving.empty())
            return failed(RuntimeError{ast::loc_of(t.choice), "the choice point '" + ast::show(t.choice).substr(0, 60) +
                                                                  "' is outside 'solve': only solve(P, H, U) decides choices"});
          T next = decide(b, s, t, r.notes);
          if (solver().stopping()) {  // projecting a value: the run ends at its first choice point
            r.kind = Resolution::Final;
            r.at.aux = solver().stop_marker();
            return r;
          }
          prog = next;
          continue;
        }
        case TurnKind::Step:
          r.kind = Resolution::Step;
          r.n = t.n;
          for (int i = 0; i < t.n; ++i) {
            const auto& br = t.br[i];
            const Node* nb = b;
            if (by_controller) {  // the controller's own actions go into its belief
              if (br.action) nb = u_.act(b, br.action, s->start);
            } else if (br.action && e_.is_reply(br.action)) {  // the world's replies are observed; its other actions stay hidden
              auto ob = u_.observe(b, br.action, s->start);
              if (!ob)
                return failed(RuntimeError{{}, "the controller's model gives the world's " + ast::show(br.action) +
                                                   " probability 0 at t=" + s->start.to_string()});
              nb = *ob;
            }
            r.ch[i] = Child{br.p, Config{rewrap(br.prog), br.s, nb, c.steps}, br.action, by_controller};
          }
          return r;
        case TurnKind::Wait:  // both wait: the clock jumps, and the belief gets tUpdate
          if (!t.wake) {
            r.kind = Resolution::Blocked;
            return r;
          }
          r.kind = Resolution::Jump;
          r.time = *t.wake;
          r.at.s = semantics::with_start(s, *t.wake);
          r.at.aux = u_.act(b, ast::compound(ast::names().tupdate, {ast::number(*t.wake)}), *t.wake);
          return r;
      }
    }
  } catch (RuntimeError& err) {  // the engine's and the solver's: a value from here up
    return failed(std::move(err));
  }
  return r;
}

namespace {
// The policy value (the solves begun, each with its value) and the solver's
// counters of a closed-loop outcome, into its sums.
template <class W>
void add_policy(ClosedStepper<W>& st, const Outcome<W>& o, Sums<W>& p) {
  for (auto& [note, w] : o.notes)
    if (note & kEntryNote) {
      p.policy += w * st.solver().value_node(note & ~kEntryNote).value;
      p.has_policy = true;
    }
  st.add_solve_stats(p.stats);
}
}  // namespace

template <class W>
std::vector<Start> closed_loop_starts(belief::Updater<W>& u, const std::vector<std::pair<Num, State>>& init, T prog) {
  auto b0 = u.initial(init);
  // project_one runs withPol(kernelProc, Main) when there are processes.
  T kernel = ast::atom(ast::names().kernel);
  prog = prog->op == ast::Op::WithPol && prog->arg(0) == kernel ? closed_program(kernel, prog->arg(1))
                                                                  : closed_program(kernel, prog);
  std::vector<Start> starts;
  for (auto& [w, s] : init) starts.push_back(Start{w, Config{prog, s, b0, 0}});
  return starts;
}

template <class W>
Report project_closed_loop(semantics::Engine& e, const std::vector<std::pair<Num, State>>& init, T prog,
                           const Limits& lim, const std::vector<QuerySpec>& qs, bool naive, bool exact) {
  belief::Updater<W> u(e);
  ClosedStepper<W> st(e, u, solve_options(lim));
  auto starts = closed_loop_starts(u, init, prog);
  Outcome<W> o = naive ? project_naive<W>(st, starts, lim) : project_exact<W>(st, starts, lim);
  if (o.error) return failed_report(*error_of(o));
  std::vector<std::unique_ptr<belief::View<W>>> views;
  auto bel = [&](const void* aux) -> const semantics::BeliefView* {
    views.push_back(std::make_unique<belief::View<W>>(u, static_cast<belief::Belief<W>>(aux)));
    return views.back().get();
  };
  std::vector<Sums<W>> parts{query_sums<W>(e, o, qs, bel)};
  add_policy(st, o, parts[0]);
  return report_from_sums<W>(e.domain(), parts, qs, exact);
}

template <class W>
Report project_from_belief(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b, T prog, bool closed,
                           const Limits& lim, const std::vector<QuerySpec>& qs, bool exact) {
  std::vector<Start> starts;
  for (auto& en : b->entries)
    starts.push_back(Start{support::num_of_weight(en.w), Config{closed ? closed_program(en.ll, prog) : ast::compound(ast::names().withpol, {en.ll, prog}), en.s,
                                                                 closed ? b : nullptr, 0}});
  std::vector<std::unique_ptr<belief::View<W>>> views;
  auto bel = [&](const void* aux) -> const semantics::BeliefView* {
    if (!aux) return nullptr;
    views.push_back(std::make_unique<belief::View<W>>(u, static_cast<belief::Belief<W>>(aux)));
    return views.back().get();
  };
  if (closed) {
    ClosedStepper<W> st(e, u, solve_options(lim));
    Outcome<W> o = project_exact<W>(st, starts, lim);
    if (o.error) return failed_report(*error_of(o));
    std::vector<Sums<W>> parts{query_sums<W>(e, o, qs, bel)};
    add_policy(st, o, parts[0]);
    return report_from_sums<W>(e.domain(), parts, qs, exact);
  }
  PlainStepper st(e);
  Outcome<W> o = project_exact<W>(st, starts, lim);
  return make_report<W>(e, o, qs, exact, bel);  // an error in `o` is the report's
}

template Report project_from_belief<double>(semantics::Engine&, belief::Updater<double>&, belief::Belief<double>, T,
                                            bool, const Limits&, const std::vector<QuerySpec>&, bool);
template Report project_from_belief<Rational>(semantics::Engine&, belief::Updater<Rational>&, belief::Belief<Rational>,
                                              T, bool, const Limits&, const std::vector<QuerySpec>&, bool);

template <class W>
Report project_exact_threads(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init, T prog,
                             bool closed, const Limits& lim, const std::vector<QuerySpec>& qs, unsigned threads,
                             bool exact) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Sums<W>> parts(init.size());
  std::atomic<size_t> next{0};
  std::mutex em;
  std::exception_ptr other;
  Limits l = lim;
  l.on_progress = nullptr;
  l.on_solve_progress = nullptr;
  auto work = [&] {
    for (;;) {
      size_t i = next.fetch_add(1);
      if (i >= init.size()) return;
      // Each task interns into a generation of its own (no locks; freed when
      // the task ends: only the numeric sums leave it). A fresh generation,
      // engine and updater per task make the order of the roots, and so every
      // floating-point sum, independent of which tasks a worker ran before.
      semantics::PrivateGeneration private_generation;
      semantics::Engine e(d);
      belief::Updater<W> u(e);
      try {
        Outcome<W> o;
        std::vector<std::unique_ptr<belief::View<W>>> views;
        std::function<const semantics::BeliefView*(const void*)> bel;
        std::unique_ptr<ClosedStepper<W>> closed_st;
        if (closed) {
          closed_st = std::make_unique<ClosedStepper<W>>(e, u, solve_options(l));
          auto all = closed_loop_starts(u, init, prog);  // the controller's prior is the whole initial belief
          std::vector<Start> one{all[i]};
          o = project_exact<W>(*closed_st, one, l);
          bel = [&](const void* aux) -> const semantics::BeliefView* {
            views.push_back(std::make_unique<belief::View<W>>(u, static_cast<belief::Belief<W>>(aux)));
            return views.back().get();
          };
        } else {
          PlainStepper st(e);
          std::vector<Start> one{Start{init[i].first, Config{prog, init[i].second, nullptr, 0}}};
          o = project_exact<W>(st, one, l);
        }
        // An error (in the outcome or a query) is parts[i].error; the first
        // part with one, in the order of the initial situations, is the report's.
        parts[i] = query_sums<W>(e, o, qs, bel);
        if (closed_st && !parts[i].error) add_policy(*closed_st, o, parts[i]);
      } catch (const RuntimeError& ex) {  // the engine's, setting up the task (the prior belief)
        parts[i].error = ex;
      } catch (...) {  // anything else (out of memory...): stop, rethrow after the join
        std::lock_guard<std::mutex> g(em);
        if (!other) other = std::current_exception();
        next = init.size();
      }
    }
  };
  std::vector<std::thread> pool;
  threads = static_cast<unsigned>(std::min<size_t>(threads, std::max<size_t>(init.size(), 1)));  // no idle workers
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (other) std::rethrow_exception(other);
  Report r = report_from_sums<W>(d, parts, qs, exact);
  if (r.error) return r;
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stats.peak_rss_kb = peak_rss_kb();
  return r;
}

template Report project_exact_threads<double>(const domain::Domain&, const std::vector<std::pair<Num, State>>&, T, bool,
                                              const Limits&, const std::vector<QuerySpec>&, unsigned, bool);
template Report project_exact_threads<Rational>(const domain::Domain&, const std::vector<std::pair<Num, State>>&, T,
                                                bool, const Limits&, const std::vector<QuerySpec>&, unsigned, bool);

template class ClosedStepper<double>;
template class ClosedStepper<Rational>;
template std::vector<Start> closed_loop_starts<double>(belief::Updater<double>&, const std::vector<std::pair<Num, State>>&, T);
template std::vector<Start> closed_loop_starts<Rational>(belief::Updater<Rational>&, const std::vector<std::pair<Num, State>>&, T);
template Report project_closed_loop<double>(semantics::Engine&, const std::vector<std::pair<Num, State>>&, T,
                                            const Limits&, const std::vector<QuerySpec>&, bool, bool);
template Report project_closed_loop<Rational>(semantics::Engine&, const std::vector<std::pair<Num, State>>&, T,
                                              const Limits&, const std::vector<QuerySpec>&, bool, bool);

}  // namespace pg::projection

#include "projection/solve.hpp"

#include <cmath>
#include <cstdlib>

#include "ast/printer.hpp"
#include "projection/closed_loop.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;

SolveOptions solve_options(const Limits& lim) {
  SolveOptions o;
  if (lim.max_configs) {
    o.max_nodes = *lim.max_configs;
    o.max_configs = lim.max_configs;
  }
  o.on_progress = lim.on_solve_progress;
  const char* memo = std::getenv("PGOLOG_SOLVE_NO_MEMO");
  o.memo = !(memo && *memo && std::string(memo) != "0");
  return o;
}

bool solve_better(double a, double b) { return support::compare_doubles(a, b) > 0; }

bool solve_better(const Rational& a, const Rational& b) { return a > b; }

template <class W>
std::optional<RuntimeError> Solver<W>::count_evaluation(T at) {
  if (++evaluations_ > opt_.max_nodes)
    return RuntimeError{ast::loc_of(at), "solve: more than " + std::to_string(opt_.max_nodes) +
                                             " decision nodes: the horizon is too large to solve exactly; give a "
                                             "shorter horizon, or a larger bound with --max-configs N"};
  if (opt_.on_progress && (evaluations_ & 63) == 0) {
    auto t = std::chrono::steady_clock::now();
    if (t - last_report_ > std::chrono::seconds(2)) {
      last_report_ = t;
      opt_.on_progress(evaluations_, hits_, std::chrono::duration<double>(t - t0_).count());
    }
  }
  return std::nullopt;
}

template <class W>
SolveId Solver<W>::decide(Belief b, const Num& now, const semantics::Turn& t) {
  Key key{b, t.solving_at, now};
  auto it = decision_index_.find(key);
  uint32_t id;
  if (it != decision_index_.end()) {
    id = it->second;
    if (decisions_[id].busy)
      return {0, RuntimeError{ast::loc_of(t.choice), "no progress: the choice point '" +
                                                          ast::show(t.choice).substr(0, 60) + "' returns to itself at time " +
                                                          now.to_string() + " with the same belief, without time passing"}};
    if (opt_.memo) {
      ++hits_;
      return {id, std::nullopt};
    }
  } else {
    id = static_cast<uint32_t>(decisions_.size());
    decision_index_.emplace(key, id);
    decisions_.push_back(Decision{b, now, t.solving_at, t.choice, t.labels, {}, 0, false});
  }
  if (auto err = count_evaluation(t.choice)) return {0, std::move(err)};
  decisions_[id].busy = true;
  std::vector<uint32_t> vals;
  size_t best = 0;
  try {
    for (size_t i = 0; i < t.solving.size(); ++i) {
      SolveId v = value(b, now, t.solving[i]);
      if (v.error) {
        decisions_[id].busy = false;
        return v;
      }
      vals.push_back(v.id);
      if (i > 0 && solve_better(values_[vals[i]].value, values_[vals[best]].value)) best = i;
    }
  } catch (...) {  // not a runtime error (out of memory...): the decision is not busy any more
    decisions_[id].busy = false;
    throw;
  }
  Decision& d = decisions_[id];
  d.busy = false;
  d.values = std::move(vals);
  d.best = best;
  return {id, std::nullopt};
}

template <class W>
SolveId Solver<W>::value(Belief b, const Num& now, T prog) {
  Key key{b, prog, now};
  auto it = value_index_.find(key);
  if (it != value_index_.end() && opt_.memo) {
    ++hits_;
    return {it->second, std::nullopt};
  }
  // From each configuration of the belief: the rest of the solve against its
  // process models, the controller keeping its own belief (closed loop).
  std::vector<Start> starts;
  for (auto& en : b->entries)
    starts.push_back(Start{support::to_num(en.w), Config{closed_program(en.ll, prog), en.s, b, 0}});
  Limits lim;
  lim.max_configs = opt_.max_configs;
  lim.collect_min = 0;
  bool was_stopping = stopping_;
  stopping_ = true;
  Outcome<W> o = project_exact<W>(st_, starts, lim);
  stopping_ = was_stopping;
  if (o.error) return {0, RuntimeError{o.error_loc, o.error_message}};
  T u = prog->arg(2);
  W v{};
  const semantics::BeliefView* saved = e_.belief();
  e_.set_belief(nullptr);  // U may not use bel (checked): a world quantity
  try {
    for (const auto* ends : {&o.finals, &o.blockeds})
      for (auto& f : *ends)
        if (f.aux != stop_marker()) v += f.w * support::weight_from<W>(e_.number_value(u, f.s));
  } catch (RuntimeError& err) {  // the engine's, evaluating U: a value from here up
    e_.set_belief(saved);
    return {0, std::move(err)};
  } catch (...) {
    e_.set_belief(saved);
    throw;
  }
  e_.set_belief(saved);
  Value node{b, now, prog, v, {}};
  for (auto& [note, w] : o.notes)
    if (!(note & kEntryNote)) {
      node.value += w * decision_value(note);
      node.next.push_back({note, w});
    }
  uint32_t id;
  if (it != value_index_.end()) {
    id = it->second;
    values_[id] = std::move(node);
  } else {
    id = static_cast<uint32_t>(values_.size());
    value_index_.emplace(key, id);
    values_.push_back(std::move(node));
  }
  return {id, std::nullopt};
}

template class Solver<double>;
template class Solver<Rational>;

}  // namespace pg::projection

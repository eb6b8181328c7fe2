// The k most probable runs for --traces: a best-first search over runs
// (probabilities only shrink along a run).
#include <cstdio>
#include <memory>
#include <queue>
#include <string>
#include <vector>

#include "projection/exact.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;
using support::weight_from;

std::vector<Trace> most_probable_runs(Stepper& st, const std::vector<Start>& starts, const Limits& lim, size_t k,
                                      bool exact, std::string& error, support::Loc& error_loc) {
  struct Path {
    std::shared_ptr<const Path> prev;
    TraceStep step;
  };
  struct Item {
    double p;
    Rational q;
    Config c;
    std::shared_ptr<const Path> path;
    size_t start;
    uint64_t steps;
    uint64_t seq;
    uint64_t depth = 0;  // moves along the run so far
    semantics::InstantGuard guard{false};  // the run's configurations at its time point
  };
  // Most probable first; among runs of equal probability the one furthest
  // along, so that ties (a fair coin: every run has probability 2^-N) are
  // followed to their end instead of breadth first; then the earlier.
  auto cmp = [](const Item& a, const Item& b) {
    if (a.p != b.p) return a.p < b.p;
    if (a.depth != b.depth) return a.depth < b.depth;
    return a.seq > b.seq;
  };
  std::priority_queue<Item, std::vector<Item>, decltype(cmp)> pq(cmp);
  uint64_t seq = 0;
  Rational total = 0;
  for (auto& s : starts) total += weight_from<Rational>(s.w);
  for (size_t i = 0; i < starts.size(); ++i) {
    Rational q = weight_from<Rational>(starts[i].w) / total;
    pq.push(Item{static_cast<double>(q), q, starts[i].c, nullptr, i, 0, seq++, 0, semantics::InstantGuard{lim.max_steps.has_value()}});
  }
  std::vector<Trace> out;
  auto finish = [&](const Item& it, const char* status, State end) {
    Trace t;
    t.p = it.p;
    t.exact = exact ? support::exact_text(it.q) : "";
    t.status = status;
    t.start_index = it.start;
    t.end = end;
    for (auto p = it.path; p; p = p->prev) t.steps.push_back(p->step);
    std::reverse(t.steps.begin(), t.steps.end());
    out.push_back(std::move(t));
  };
  constexpr uint64_t kBudget = 5000000;
  uint64_t budget = kBudget;
  try {
    while (!pq.empty() && out.size() < k && budget-- > 0) {
      Item it = pq.top();
      pq.pop();
      Resolution r = st.resolve(it.c);
      switch (r.kind) {
        case Resolution::Error:
          throw std::move(*r.error);
        case Resolution::Final:
          finish(it, "final", r.at.s);
          break;
        case Resolution::Blocked:
          finish(it, "blocked", r.at.s);
          break;
        case Resolution::Jump: {
          if (lim.horizon && *lim.horizon < r.time) {
            finish(it, "cut", r.at.s);
            break;
          }
          T tu = ast::compound(ast::names().tupdate, {ast::number(r.time)});
          auto p = std::make_shared<const Path>(Path{it.path, TraceStep{r.time, tu}});
          Item next{it.p, it.q, r.at, p, it.start, it.steps, seq++, it.depth + 1, it.guard};
          next.guard.new_instant();
          pq.push(std::move(next));
          break;
        }
        case Resolution::Step:
          if (lim.max_steps && it.steps >= *lim.max_steps) {
            finish(it, "cut", r.at.s);
            break;
          }
          for (int j = 0; j < r.n; ++j) {
            auto path = it.path;
            if (r.ch[j].action)
              path = std::make_shared<const Path>(Path{it.path, TraceStep{r.at.s->start, r.ch[j].action}});
            Rational q = it.q * weight_from<Rational>(r.ch[j].p);
            Item next{static_cast<double>(q), q, r.ch[j].c, path, it.start, it.steps + 1, seq++, it.depth + 1, it.guard};
            if (auto err = next.guard.step(st.engine(), next.c.prog, next.c.s, next.c.aux, r.at.s->start)) throw std::move(*err);
            pq.push(std::move(next));
          }
          break;
      }
    }
  } catch (const RuntimeError& e) {
    error = e.message;
    error_loc = e.loc;
  }
  if (error.empty() && out.size() < k && !pq.empty())
    std::fprintf(stderr,
                 "pgolog: note: --traces: the search for the most probable runs stopped after %llu steps with %zu "
                 "of %zu runs\n",
                 static_cast<unsigned long long>(kBudget), out.size(), k);
  return out;
}

}  // namespace pg::projection

#include "cli/project_one.hpp"

#include <algorithm>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "projection/closed_loop.hpp"
#include "projection/initial.hpp"
#include "projection/partition.hpp"
#include "projection/sampling.hpp"

namespace pg::cli {

using projection::Report;

std::vector<std::pair<std::string, std::string>> initial_values(const domain::Domain& d, semantics::State s) {
  std::vector<ast::T> keys;
  for (auto& in : d.inits)
    if (in.fluent->ground) keys.push_back(in.fluent);
  for (auto& [k, v] : s->kv()) keys.push_back(k);
  std::vector<std::pair<std::string, std::string>> out;
  for (ast::T k : keys) {
    std::string name = ast::show(k);
    if (std::any_of(out.begin(), out.end(), [&](auto& p) { return p.first == name; })) continue;
    out.push_back({name, ast::show(semantics::value_of(d, s, k))});
  }
  std::sort(out.begin(), out.end());
  return out;
}

ProjectResult project_one(const domain::Domain& d, const std::string& main,
                          const std::vector<projection::QuerySpec>& qs, const ProjectOptions& o) {
  ProjectResult res;
  auto failed = [&res](semantics::RuntimeError err) {
    res.error = std::move(err);
    return std::move(res);
  };
  const projection::Limits& lim = o.lim;
  bool closed = check::uses_belief(d, main);
  semantics::Engine e(d);
  bool draw_priors = o.samples && !closed && d.initial_beliefs.empty() && !o.traces;
  std::vector<std::pair<support::Num, semantics::State>> init;
  if (!draw_priors) {
    auto is = projection::initial_situations(e, lim.max_configs);
    if (is.error) return failed(std::move(*is.error));
    init = std::move(is.situations);
  }
  res.nstarts = draw_priors ? 0 : init.size();
  ast::T mainp = ast::atom(main);
  ast::T prog = d.has_processes() ? ast::compound("withPol", {ast::atom(ast::names().kernel), mainp}) : mainp;
  Report& r = res.report;
  if (o.samples) {
    projection::SampleOptions so;
    so.samples = *o.samples;
    so.seed = o.seed;
    so.threads = o.threads;
    so.closed_loop = closed;
    so.progress = o.progress;
    so.draw_priors = draw_priors;
    r = projection::project_sampled(d, init, prog, lim, qs, so);
  } else if (o.threads_given && !o.no_merge) {
    r = o.exact ? projection::project_exact_threads<support::Rational>(d, init, prog, closed, lim, qs, o.threads, true)
                : projection::project_exact_threads<double>(d, init, prog, closed, lim, qs, o.threads, false);
  } else if (closed) {
    r = o.exact ? projection::project_closed_loop<support::Rational>(e, init, prog, lim, qs, o.no_merge, true)
                : projection::project_closed_loop<double>(e, init, prog, lim, qs, o.no_merge, false);
  } else if (auto classes = projection::never_meeting_classes(d, init); !o.no_merge && classes.size() > 1) {
    // Initial situations that can never meet are projected class by class.
    r = o.exact ? projection::project_exact_by_class<support::Rational>(d, init, classes, prog, lim, qs, true)
                : projection::project_exact_by_class<double>(d, init, classes, prog, lim, qs, false);
  } else {
    // Merged exact projection runs in relative time (docs/architecture.md).
    projection::PlainStepper st(e, !o.no_merge);
    std::vector<projection::Start> starts;
    for (auto& [w, s] : init) starts.push_back({w, projection::Config{prog, s, nullptr, 0}});
    if (o.exact) {
      auto out = o.no_merge ? projection::project_naive<support::Rational>(st, starts, lim)
                            : projection::project_exact<support::Rational>(st, starts, lim);
      r = projection::make_report(e, out, qs, true, nullptr);  // an error in `out` is the report's
    } else {
      auto out = o.no_merge ? projection::project_naive<double>(st, starts, lim)
                            : projection::project_exact<double>(st, starts, lim);
      r = projection::make_report(e, out, qs, false, nullptr);
    }
  }
  if (r.error) return failed(std::move(*r.error));
  r.program = main;
  if (!o.traces) return res;
  std::string err;
  support::Loc eloc;
  size_t k = *o.traces;
  projection::Limits tl = lim;
  tl.explain = false;
  std::vector<projection::Trace> traces;
  res.traced = true;
  res.sampled_traces = o.samples.has_value();
  auto runs = [&](projection::Stepper& st, const std::vector<projection::Start>& starts) {
    if (o.samples) return projection::sampled_runs(st, starts, tl, k, o.seed, err, eloc);
    return projection::most_probable_runs(st, starts, tl, k, o.exact, err, eloc);
  };
  if (closed) {
    belief::Updater<double> u(e);
    projection::ClosedStepper<double> st(e, u);
    traces = runs(st, projection::closed_loop_starts(u, init, prog));
  } else {
    projection::PlainStepper st(e);
    std::vector<projection::Start> starts;
    for (auto& [w, s] : init) starts.push_back({w, projection::Config{prog, s, nullptr, 0}});
    traces = runs(st, starts);
  }
  if (!err.empty()) return failed({eloc, err});
  for (auto& t : traces) {
    TraceOut to;
    to.initial = initial_values(d, init[t.start_index].second);
    to.trace = std::move(t);
    res.traces.push_back(std::move(to));
  }
  return res;
}

}  // namespace pg::cli

#include "projection/sampling.hpp"

#include "projection/run_walker.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "projection/closed_loop.hpp"

namespace pg::projection {

using semantics::RuntimeError;

uint64_t clock_seed() {
  return static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()) % 1000000007ull;
}

uint64_t mix_seed(uint64_t seed, uint64_t i) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * (i + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }

std::pair<double, double> wilson(uint64_t k, uint64_t n) {
  if (n == 0) return {0, 1};
  const double z = 1.959963984540054;
  double p = static_cast<double>(k) / static_cast<double>(n), nn = static_cast<double>(n);
  double den = 1 + z * z / nn;
  double centre = (p + z * z / (2 * nn)) / den;
  double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / den;
  double lo = k == 0 ? 0.0 : std::max(0.0, centre - half);
  double hi = k == n ? 1.0 : std::min(1.0, centre + half);
  return {lo, hi};
}

namespace {

struct DistLess {
  bool operator()(const DistValue& a, const DistValue& b) const { return dist_less(a, b); }
};

struct Acc {
  uint64_t final = 0, blocked = 0, cut = 0;
  std::vector<uint64_t> hits;      // probability queries
  std::vector<double> sum, sum2;   // expectation queries
  std::vector<uint64_t> count;     // final runs where the query's condition holds
  std::vector<std::map<DistValue, uint64_t, DistLess>> dist;  // dist queries
  ExplainSums<double> explain;  // --explain: counts of runs
  Stats stats;
};

double uniform(std::mt19937_64& g) { return uniform01(g); }

void worker(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init, T prog, const Limits& lim,
            const std::vector<QuerySpec>& qs, const std::vector<QueryForm>& forms, const SampleOptions& opt,
            std::atomic<uint64_t>& next, Acc& acc, std::optional<RuntimeError>& error, std::mutex& em,
            std::atomic<uint64_t>& done, std::exception_ptr& other) {
  // Every worker interns into its own generation: no locks, and in plain
  // projection the terms of finished runs are collected between runs.
  semantics::PrivateGeneration private_generation;
  semantics::Engine e(d);
  belief::Updater<double> u(e);
  std::unique_ptr<Stepper> st;
  std::vector<Start> starts;
  if (opt.closed_loop) {
    st = std::make_unique<ClosedStepper<double>>(e, u);
    starts = closed_loop_starts(u, init, prog);
  } else {
    st = std::make_unique<PlainStepper>(e);
    for (auto& [w, s] : init) starts.push_back(Start{w, Config{prog, s, nullptr, 0}});
  }
  double total = 0;
  for (auto& s : starts) total += s.w.to_double();
  acc.hits.assign(qs.size(), 0);
  acc.sum.assign(qs.size(), 0);
  acc.sum2.assign(qs.size(), 0);
  acc.count.assign(qs.size(), 0);
  acc.dist.assign(qs.size(), {});
  const bool collect = !opt.closed_loop && ast::gc::open() && semantics::state_gc::open();
  size_t threshold = lim.collect_min ? lim.collect_min : SIZE_MAX;
  auto young = [] { return ast::gc::young_count() + semantics::state_gc::young_count(); };
  // Collects when due: live are the starting configurations and, within a
  // run, the run's current configuration.
  auto collect_if_due = [&](const Config* current) {
    if (!collect || young() <= threshold) return;
    auto mark = [](const Config& c) {
      ast::gc::mark(c.prog);
      semantics::state_gc::mark(c.s);
    };
    if (current) mark(*current);
    for (auto& s0 : starts) mark(s0.c);
    e.prune_dead();
    acc.stats.collected += semantics::state_gc::sweep();
    acc.stats.collected += ast::gc::sweep();
    ++acc.stats.collections;
    threshold = std::max<size_t>(lim.collect_min, 2 * young());
  };
  // The first error of any worker ends the sampling (the other workers stop
  // before their next run).
  auto stop_with = [&](const RuntimeError& err) {
    std::lock_guard<std::mutex> l(em);
    if (!error) error = err;
    next = opt.samples;
  };
  try {
    for (bool stopped = false; !stopped;) {
      collect_if_due(nullptr);
      uint64_t i = next.fetch_add(1);
      if (i >= opt.samples) break;
      std::mt19937_64 g(mix_seed(opt.seed, i));
      Config c;
      if (opt.draw_priors) {
        c = Config{prog, e.sample_initial_state([&] { return uniform(g); }), nullptr, 0};
      } else {
        double r = uniform(g) * total;
        size_t k = 0;
        while (k + 1 < starts.size() && r >= starts[k].w.to_double()) r -= starts[k++].w.to_double();
        c = starts[k].c;
      }
      RunWalker run(*st, std::nullopt, lim.max_steps);
      run.limit_configs(lim.max_configs, "projection stopped");
      for (bool going = true; going;) {
        collect_if_due(&c);
        RunWalker::Move m = run.next(c, [&] { return uniform(g); });
        const Resolution& res = m.res;
        ++acc.stats.configurations;
        switch (m.kind) {
          case RunWalker::Kind::Error:
            stop_with(*res.error);
            stopped = true;
            going = false;
            break;
          case RunWalker::Kind::Final: {
            ++acc.final;
            belief::View<double> view(u, static_cast<belief::Belief<double>>(res.at.aux));
            e.set_belief(res.at.aux ? &view : nullptr);
            for (size_t q = 0; q < qs.size(); ++q) try {
              const QueryForm& f = forms[q];
              if (f.cond && !e.holds(f.cond, res.at.s)) continue;
              ++acc.count[q];
              switch (f.kind) {
                case QueryKind::Probability:
                  if (e.holds(f.expr, res.at.s)) ++acc.hits[q];
                  break;
                case QueryKind::Distribution:
                  ++acc.dist[q][dist_value(e, f, res.at.s)];
                  break;
                case QueryKind::Expectation: {
                  double v = e.number_value(f.expr, res.at.s).to_double();
                  acc.sum[q] += v;
                  acc.sum2[q] += v * v;
                  break;
                }
              }
            } catch (semantics::RuntimeError& err) {
              locate_query_error(err, qs[q]);
              throw;
            }
            e.set_belief(nullptr);
            going = false;
            break;
          }
          case RunWalker::Kind::Blocked:
            ++acc.blocked;
            if (lim.explain) {
              belief::View<double> view(u, static_cast<belief::Belief<double>>(res.at.aux));
              e.set_belief(res.at.aux ? &view : nullptr);
              explain_blocked(e, res.at, 1.0, acc.explain);
              e.set_belief(nullptr);
            }
            going = false;
            break;
          case RunWalker::Kind::CutHorizon:  // not given a horizon: the Jump case decides
          case RunWalker::Kind::Jump:
            ++acc.stats.transitions;
            if (lim.horizon && *lim.horizon < res.time) {
              ++acc.cut;
              if (lim.explain) explain_cut(e, res.at, true, c.s->start, 1.0, acc.explain);
              going = false;
              break;
            }
            c = res.at;
            break;
          case RunWalker::Kind::CutSteps:
            ++acc.cut;
            if (lim.explain) explain_cut(e, res.at, false, res.at.s->start, 1.0, acc.explain);
            going = false;
            break;
          case RunWalker::Kind::Step:
            ++acc.stats.transitions;
            c = res.ch[m.pick].c;
            break;
        }
      }
      if (!stopped) ++done;
    }
  } catch (const RuntimeError& ex) {  // the engine's, evaluating a query or drawing a start: a value from here up
    stop_with(ex);
  } catch (...) {  // anything else (out of memory...): stop, rethrow after the join
    std::lock_guard<std::mutex> l(em);
    if (!other) other = std::current_exception();
    next = opt.samples;
  }
  acc.stats.terms = ast::interned_count();
  acc.stats.states = semantics::interned_states();
}

}  // namespace

Report project_sampled(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init, T prog,
                       const Limits& lim, const std::vector<QuerySpec>& qs, const SampleOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<QueryForm> forms;
  for (auto& q : qs) forms.push_back(query_form(d, q.expr));
  std::atomic<uint64_t> next{0}, done{0};
  std::vector<Acc> accs(opt.threads);
  std::optional<RuntimeError> error;
  std::mutex em;
  std::exception_ptr other;
  std::vector<std::thread> ths;
  const unsigned threads = static_cast<unsigned>(std::min<uint64_t>(opt.threads, opt.samples));  // no idle workers
  for (unsigned t = 1; t < threads; ++t)
    ths.emplace_back([&, t] { worker(d, init, prog, lim, qs, forms, opt, next, accs[t], error, em, done, other); });
  std::atomic<bool> finished{false};
  std::thread progress;
  if (opt.progress) {
    progress = std::thread([&] {
      auto start = std::chrono::steady_clock::now();
      bool shown = false;
      while (!finished) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1) && !finished) {
          std::fprintf(stderr, "\rsampling: %llu / %llu runs", static_cast<unsigned long long>(done.load()),
                       static_cast<unsigned long long>(opt.samples));
          shown = true;
        }
      }
      if (shown) std::fprintf(stderr, "\r%60s\r", "");
    });
  }
  worker(d, init, prog, lim, qs, forms, opt, next, accs[0], error, em, done, other);
  for (auto& th : ths) th.join();
  finished = true;
  if (progress.joinable()) progress.join();
  if (other) std::rethrow_exception(other);
  if (error) return failed_report(*error);
  Acc all;
  all.hits.assign(qs.size(), 0);
  all.sum.assign(qs.size(), 0);
  all.sum2.assign(qs.size(), 0);
  all.count.assign(qs.size(), 0);
  all.dist.assign(qs.size(), {});
  for (auto& a : accs) {
    all.final += a.final;
    all.blocked += a.blocked;
    all.cut += a.cut;
    all.stats.configurations += a.stats.configurations;
    all.stats.transitions += a.stats.transitions;
    all.stats.collected += a.stats.collected;
    all.stats.terms = std::max(all.stats.terms, a.stats.terms);
    all.stats.states = std::max(all.stats.states, a.stats.states);
    all.stats.collections += a.stats.collections;
    for (size_t q = 0; q < qs.size(); ++q) {
      all.hits[q] += a.hits[q];
      all.sum[q] += a.sum[q];
      all.sum2[q] += a.sum2[q];
      all.count[q] += a.count[q];
      for (auto& [v, c] : a.dist[q]) all.dist[q][v] += c;
    }
    all.explain.add(a.explain);
  }
  Report r;
  double n = static_cast<double>(opt.samples);
  r.final = static_cast<double>(all.final) / n;
  r.blocked = static_cast<double>(all.blocked) / n;
  r.cut = static_cast<double>(all.cut) / n;
  r.samples = opt.samples;
  r.seed = opt.seed;
  if (lim.explain) r.explain = explanation_of(all.explain, n, false);
  for (size_t q = 0; q < qs.size(); ++q) {
    const QueryForm& f = forms[q];
    QueryResult qr;
    qr.name = qs[q].name;
    qr.formula = ast::show(qs[q].expr);
    qr.probability = f.kind == QueryKind::Probability;
    qr.distribution = f.kind == QueryKind::Distribution;
    // As in exact projection: unconditioned probabilities and distributions
    // are fractions of all runs, the rest fractions of the final runs where
    // the condition holds.
    uint64_t den = f.cond || f.kind == QueryKind::Expectation ? all.count[q] : opt.samples;
    if (den == 0) {
      qr.undefined = f.cond != nullptr;
      r.queries.push_back(qr);
      continue;
    }
    double dn = static_cast<double>(den);
    switch (f.kind) {
      case QueryKind::Probability:
        qr.value = static_cast<double>(all.hits[q]) / dn;
        qr.interval = wilson(all.hits[q], den);
        break;
      case QueryKind::Distribution:
        for (auto& [v, c] : all.dist[q]) {
          DistEntry de;
          de.value = v;
          de.p = static_cast<double>(c) / dn;
          de.interval = wilson(c, den);
          qr.values.push_back(de);
        }
        break;
      case QueryKind::Expectation: {
        double m = all.sum[q] / dn;
        double var = den > 1 ? std::max(0.0, (all.sum2[q] - dn * m * m) / (dn - 1)) : 0.0;
        double half = 1.959963984540054 * std::sqrt(var / dn);
        qr.value = m;
        qr.interval = std::make_pair(m - half, m + half);
        break;
      }
    }
    r.queries.push_back(qr);
  }
  r.stats = all.stats;
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stats.peak_rss_kb = peak_rss_kb();
  return r;
}

}  // namespace pg::projection

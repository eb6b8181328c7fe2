// Monte Carlo projection (--samples N): sampled runs, plain or closed loop,
// with 95% intervals (Wilson for probabilities, normal for expectations).
// Sample i draws from its own generator seeded by (seed, i), so results do
// not depend on how samples are spread over threads.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "projection/report.hpp"

namespace pg::projection {

struct SampleOptions {
  uint64_t samples = 1000;
  uint64_t seed = 0;
  unsigned threads = 1;
  bool closed_loop = false;
  bool progress = false;  // a progress line on stderr (on a terminal)
  // Draw each sample's initial state from the independent priors instead of
  // from `init` (plain projection without initial_belief; `init` may be empty).
  bool draw_priors = false;
};

// A seed from the clock, for runs without --seed.
uint64_t clock_seed();
// splitmix64: derives independent seeds.
uint64_t mix_seed(uint64_t seed, uint64_t i);
// A uniform number in [0, 1) from 53 random bits.
double uniform01(std::mt19937_64& g);

Report project_sampled(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init, T prog,
                       const Limits& lim, const std::vector<QuerySpec>& qs, const SampleOptions& opt);

// --traces K with --samples: the first K sampled runs, action by action.
// Run i draws exactly as sample i of project_sampled does with `starts`
// enumerated (the same generator, seeded by (seed, i), and the same draws),
// so trace i is the i-th sampled run. Trace::p is the run's probability.
std::vector<Trace> sampled_runs(Stepper& st, const std::vector<Start>& starts, const Limits& lim, size_t k,
                                uint64_t seed, std::string& error, support::Loc& error_loc);

// Wilson score interval (95%) for k successes in n trials.
std::pair<double, double> wilson(uint64_t k, uint64_t n);

}  // namespace pg::projection

// libFuzzer target: a program that checks cleanly is projected exactly
// under tight limits (horizon 20, 100 steps, 500 configurations), from its
// initial situations (at most 500), as pgolog project does: merged, in
// relative time, through the resolution cache (docs/architecture.md); one
// that no limit cut is projected again through the summaries and by the
// absolute engine, and the three must agree; and without --max-configs,
// carrying time-point graphs over and not, which must agree bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "check/checker.hpp"
#include "fuzz_common.hpp"
#include "projection/exact.hpp"
#include "projection/initial.hpp"
#include "projection/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  pg::fuzz::on_big_stack([&] {
    using namespace pg;
    domain::Domain d;
    support::Diagnostics diags;
    if (!fuzz::load_input(d, text, diags)) return;
    check::CheckOptions co;
    co.require_main = true;
    co.rp = check::CheckOptions::Rp::Belief;
    check::check_domain(d, diags, co);
    if (diags.has_errors()) return;
    semantics::Engine e(d);
    projection::Limits lim;
    lim.horizon = support::Num(20);
    lim.max_steps = 100;
    lim.max_configs = 500;
    try {
      auto is = projection::initial_situations(e, lim.max_configs);
      if (is.error) return;  // a located error in the user's program: fine
      auto& init = is.situations;
      ast::T mainp = ast::atom("main");
      ast::T prog = d.has_processes() ? ast::compound("withPol", {ast::atom(ast::names().kernel), mainp}) : mainp;
      projection::PlainStepper st(e, /*relative=*/true);
      std::vector<projection::Start> starts;
      for (auto& [w, s] : init) starts.push_back({w, projection::Config{prog, s, nullptr, 0}});
      auto o = projection::project_exact<double>(st, starts, lim);
      if (!o.error) (void)projection::make_report(e, o, {}, false, nullptr);
      // Differential: a projection that no limit cut is projected again
      // without --max-steps, where whole-time-point summaries replay the
      // time points that come back (projection/summary.hpp); it explores
      // the same runs (none was cut), so it ends as soon, and its masses
      // must be the same up to rounding.
      if (!o.error && o.cut == 0) {
        projection::Limits l2 = lim;
        l2.max_steps.reset();
        semantics::Engine e2(d);
        projection::PlainStepper st2(e2, /*relative=*/true);
        auto o2 = projection::project_exact<double>(st2, starts, l2);
        auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); };
        if (o2.error != o.error || !near(o2.final, o.final) || !near(o2.blocked, o.blocked) || !near(o2.cut, o.cut)) {
          std::fprintf(stderr, "fuzz_project: projections differ: final %.17g/%.17g blocked %.17g/%.17g cut %.17g/%.17g error %d/%d %s\n",
                       o.final, o2.final, o.blocked, o2.blocked, o.cut, o2.cut, o.error, o2.error, o2.error_message.c_str());
          std::abort();
        }
        // And by the absolute engine, which caches no resolution (no
        // footprints, no summaries): the same masses and the same final
        // states with the same weights (states are interned in one table,
        // so equal states are one pointer).
        semantics::Engine e3(d);
        projection::PlainStepper st3(e3, /*relative=*/false);
        auto o3 = projection::project_exact<double>(st3, starts, l2);
        bool same = o3.error == o2.error && near(o3.final, o2.final) && near(o3.blocked, o2.blocked);
        if (same && !o2.error) {
          std::map<semantics::State, double> f2, f3;
          for (auto& f : o2.finals) f2[f.s] += f.w;
          for (auto& f : o3.finals) f3[f.s] += f.w;
          same = f2.size() == f3.size();
          for (auto& [st_, w] : f2) same = same && f3.count(st_) && near(f3[st_], w);
        }
        if (!same) {
          std::fprintf(stderr, "fuzz_project: relative and absolute projections differ: final %.17g/%.17g blocked %.17g/%.17g finals %zu/%zu error %d/%d %s\n",
                       o2.final, o3.final, o2.blocked, o3.blocked, o2.finals.size(), o3.finals.size(), o2.error, o3.error,
                       o3.error_message.c_str());
          std::abort();
        }
        // Without --max-configs (which keeps the driver from carrying a time
        // point's graph over to the next, projection/exact_carry.cpp): it explores
        // the same runs, and carried or built anew, the graph must give the
        // same doubles, bit for bit, and the same counts.
        projection::Limits l4 = l2;
        l4.max_configs.reset();
        projection::Limits l5 = l4;
        l5.carry_graphs = false;
        semantics::Engine e4(d), e5(d);
        projection::PlainStepper st4(e4, /*relative=*/true), st5(e5, /*relative=*/true);
        auto o4 = projection::project_exact<double>(st4, starts, l4);
        auto o5 = projection::project_exact<double>(st5, starts, l5);
        bool same45 = o4.error == o5.error && o4.final == o5.final && o4.blocked == o5.blocked && o4.cut == o5.cut &&
                      o4.finals.size() == o5.finals.size() && o4.stats.configurations == o5.stats.configurations &&
                      o4.stats.transitions == o5.stats.transitions && o4.stats.merges == o5.stats.merges &&
                      o4.stats.peak_configurations == o5.stats.peak_configurations;
        for (size_t i = 0; same45 && i < o4.finals.size(); ++i)
          same45 = o4.finals[i].s == o5.finals[i].s && o4.finals[i].w == o5.finals[i].w;
        if (!same45) {
          std::fprintf(stderr, "fuzz_project: carried and new graphs differ: final %.17g/%.17g blocked %.17g/%.17g configurations %llu/%llu (carried %llu) error %d/%d %s\n",
                       o4.final, o5.final, o4.blocked, o5.blocked, (unsigned long long)o4.stats.configurations,
                       (unsigned long long)o5.stats.configurations, (unsigned long long)o4.stats.carried, o4.error, o5.error,
                       o5.error_message.c_str());
          std::abort();
        }
      }
    } catch (const semantics::RuntimeError&) {
      // a located error in the user's program: fine
    }
  });
  return 0;
}

// libFuzzer target: a program that checks cleanly is projected exactly
// under tight limits (horizon 50, 200 steps, 2000 configurations), from its
// initial situations (at most 2000), as pgolog project does: merged, in
// relative time, through the resolution cache (docs/architecture.md).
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
    lim.horizon = support::Num(50);
    lim.max_steps = 200;
    lim.max_configs = 2000;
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
    } catch (const semantics::RuntimeError&) {
      // a located error in the user's program: fine
    }
  });
  return 0;
}

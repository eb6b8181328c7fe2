// check_domain: the passes of passes.hpp in order over the user's clauses
// (the prelude is trusted), then the GOLOG_rp pass on the main program.
#include "check/checker.hpp"
#include "check/passes.hpp"
#include "check/syntax_util.hpp"

namespace pg::check {

namespace {

// The GOLOG_rp pass's violations as errors.
void report(const std::vector<RpViolation>& vs, support::Diagnostics& diags) {
  for (auto& v : vs) diags.error(v.loc, v.message);
}

}  // namespace

void check_domain(const domain::Domain& d, support::Diagnostics& diags, const CheckOptions& opt) {
  size_t before = diags.error_count();
  domain::check_params(d, diags);
  if (diags.error_count() > before) return;  // a bad --set: its consequences are not worth reporting
  for (auto& cl : d.clauses) {
    if (from_stdlib(*cl)) continue;
    names_clause(d, *cl, diags);
    values_clause(d, *cl, diags);
  }
  check_solve(d, opt.main, diags);
  check_belief_places(d, diags);
  check_fork_names(d, diags);
  if (opt.loops != CheckOptions::Loops::Off) check_loops(d, opt.loops == CheckOptions::Loops::All ? "" : opt.main, diags);
  const auto* mainp = d.proc(ast::sym(opt.main), 0);
  if (!mainp) {
    if (opt.require_main) diags.error({}, "no main program: define proc(" + opt.main + ", ...) or give --main NAME");
    return;
  }
  bool rp = opt.rp == CheckOptions::Rp::On ||
            (opt.rp == CheckOptions::Rp::Auto && (d.has_processes() || uses_belief(d, opt.main))) ||
            (opt.rp == CheckOptions::Rp::Belief && uses_belief(d, opt.main));
  if (rp && mainp->syn)
    report(rp_violations(d, mainp->syn->args[1], "GOLOG_rp main program '" + opt.main + "'", opt.main), diags);
}

void check_program_term(const domain::Domain& d, const syntax::SynTerm& t, bool rp, support::Diagnostics& diags) {
  names_program(d, t, diags);
  values_term(d, t, diags);
  check_solve_program(d, t, diags);
  check_fork_names_in(d, t, diags);
  if (rp) report(rp_violations(d, t, "GOLOG_rp program"), diags);
}

}  // namespace pg::check

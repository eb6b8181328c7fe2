// pgolog policy: the optimal policy of a plan with solve from the initial
// belief (CLI.md), as text, JSON or a Graphviz graph.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ast/printer.hpp"
#include "cli/common.hpp"
#include "cli/json_error.hpp"
#include "cli/policy_output.hpp"
#include "projection/closed_loop.hpp"
#include "projection/initial.hpp"
#include "projection/policy.hpp"

namespace pg::cli {

namespace {

template <class W>
projection::Policy policy_of(semantics::Engine& e, ast::T prog, const projection::Limits& lim,
                             const std::vector<std::pair<std::string, ast::T>>& watch, bool exact) {
  auto init = projection::initial_situations(e);
  if (init.error) {
    projection::Policy failed;
    failed.error = std::move(init.error);
    return failed;
  }
  belief::Updater<W> u(e);
  auto starts = projection::closed_loop_starts(u, init.situations, prog);
  return projection::build_policy<W>(e, u, starts, lim, watch, exact);
}

}  // namespace

int cmd_policy(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")
      ("main", po::value<std::string>()->default_value("main"), "entry procedure (a plan with solve)")
      ("set", po::value<std::vector<std::string>>(), kSetHelp)
      ("watch", po::value<std::vector<std::string>>(), "print bel(FORMULA) at every choice point; repeatable")
      ("exact", "exact rational arithmetic; values and probabilities also printed as fractions")
      ("max-configs", po::value<uint64_t>(), "stop with an error after N decision nodes (default 1000000), or once N configurations are live")
      ("format", po::value<std::string>()->default_value("text"), "output format: text, json or dot (a Graphviz graph)")
      ("file", po::value<std::string>(), "input file");
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  int rc = parse_options("policy", "FILE [options]\n\nThe optimal policy of a plan with solve from the initial belief: every choice point it reaches, with\nthe probability of reaching it, its time, the watched beliefs, the value of each option and the option taken.", opts, pos, args, vm);
  if (rc >= 0) return rc;
  if (!vm.count("file")) return usage_error("policy", "no input file");
  std::string format = vm["format"].as<std::string>();
  if (format != "text" && format != "json" && format != "dot")
    return usage_error("policy", "--format must be text, json or dot");
  bool exact = vm.count("exact") > 0;
  projection::Limits lim;
  if (vm.count("max-configs")) lim.max_configs = vm["max-configs"].as<uint64_t>();
  std::string file = vm["file"].as<std::string>();
  std::string main = vm["main"].as<std::string>();

  std::map<std::string, syntax::SynTerm> sets;  // --set: parameter values, checked when the file is loaded
  if (int src = read_sets_or_fail("policy", vm, sets, format == "json"); src >= 0) return src;
  support::Diagnostics diags;
  domain::Domain d;
  d.param_overrides = sets;
  if (!load_and_check(file, main, check::CheckOptions::Rp::Belief, d, diags)) {
    if (format == "json") print_json_errors(diags);
    return kFail;
  }
  std::vector<std::pair<std::string, ast::T>> watch;
  if (vm.count("watch"))
    for (auto& w : vm["watch"].as<std::vector<std::string>>()) {
      ast::T t;
      if (parse_cli_term("watch", w, d, t, diags)) watch.push_back({w, t});  // a formula (check::check_watch)
    }
  if (diags.has_errors()) {
    print_diags(diags);
    if (format == "json") print_json_errors(diags);
    return kFail;
  }
  print_diags(diags);
  semantics::Engine e(d);
  ast::T prog = ast::atom(main);
  projection::Policy pol = exact ? policy_of<support::Rational>(e, prog, lim, watch, true)
                                 : policy_of<double>(e, prog, lim, watch, false);
  if (pol.error) {
    const semantics::RuntimeError& err = *pol.error;
    std::cout.flush();
    print_runtime_error(err);
    if (format == "json") print_json_error(err.loc, err.message);
    return kFail;
  }
  if (!pol.value) {
    std::string msg = "'" + main + "' reaches no solve(P, H, U): there is no policy to show";
    std::cerr << "pgolog policy: error: " << msg << "\n";
    if (format == "json") print_json_error({}, msg);
    return kFail;
  }
  if (format == "json")
    print_policy_json(pol, main, exact);
  else if (format == "dot")
    print_policy_dot(pol, main);
  else
    print_policy_text(pol, main, file, exact);
  return kOk;
}

}  // namespace pg::cli

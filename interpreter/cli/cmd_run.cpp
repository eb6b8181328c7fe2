#include <fmt/format.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "ast/printer.hpp"
#include "cli/common.hpp"
#include "cli/json_error.hpp"
#include "cli/run_output.hpp"
#include "grammar/parser.hpp"
#include "online/run.hpp"
#include "projection/initial.hpp"
#include "projection/sampling.hpp"
#include "support/format.hpp"
#include "support/interrupt.hpp"

namespace pg::cli {

namespace {

// The exit code of a finished run (its end event already printed): 1 after
// an error (reported as a diagnostic), 128 + the signal after SIGINT/SIGTERM.
template <class W>
int run_exit_code(const online::RunResult<W>& res) {
  if (res.status == "interrupted") {
    std::cerr << "pgolog run: " << res.message << "\n";
    return 128 + support::interrupt_signal();
  }
  if (res.status == "error") {
    support::Diagnostics ds;
    ds.error(res.loc, res.message);
    print_diags(ds);
    return kFail;
  }
  return kOk;
}

template <class W>
int do_run(semantics::Engine& e, const std::vector<std::pair<support::Num, semantics::State>>& init, ast::T prog,
           const online::RunOptions& ro, const std::vector<std::pair<ast::T, ast::T>>& truth, bool json,
           const std::string& file, const std::string& main) {
  const domain::Domain& d = e.domain();
  belief::Updater<W> u(e);
  if (ro.particles) u.set_particles(ro.particles, projection::mix_seed(ro.seed, 2));
  auto b0 = u.initial(init);
  RunPrinter pr(d, json, !ro.watch.empty());
  // A run that waits (for the environment, for the wall clock) shows each event at once.
  pr.set_flush_each(!ro.env_command.empty() || ro.clock == online::Clock::Realtime);
  auto sink = [&](const online::Event& ev) {
    pr.event(ev);
    auto warnings = u.take_warnings();
    if (!warnings.empty()) pr.flush();  // the events before the warnings, as on a terminal
    for (auto& w : warnings) std::cerr << "pgolog run: warning: " << w << "\n";
  };
  if (ro.env_command.empty()) {
    // The true initial situation: drawn from the prior, or the one --truth fixes.
    std::mt19937_64 g(projection::mix_seed(ro.seed, 1));
    size_t pick = 0;
    semantics::State s0 = nullptr;
    // The truth comes from the exact prior, even when the controller keeps particles.
    belief::Updater<W> exact_prior(e);
    auto prior = ro.particles ? exact_prior.initial(init) : b0;
    if (truth.empty()) {
      pick = online::draw_entry(prior, g);
      s0 = prior->entries[pick].s;
    } else {
      std::vector<std::pair<double, semantics::State>> ok;
      for (auto& en : prior->entries) {
        bool all = true;
        for (auto& [k, v] : truth) {
          ast::T cur = semantics::value_of(d, en.s, k);
          if (!(cur == v || (cur->is_num() && v->is_num() && cur->num == v->num))) all = false;
        }
        if (all) ok.push_back({support::to_double(en.w), en.s});
      }
      if (ok.empty()) {
        std::vector<std::pair<ast::T, ast::T>> upd(truth.begin(), truth.end());
        s0 = semantics::with_updates(d, prior->entries[0].s, upd);
        std::cerr << "pgolog run: warning: the --truth situation has probability 0 under the initial belief\n";
      } else {
        double total = 0;
        for (auto& x : ok) total += x.first;
        double r = std::uniform_real_distribution<double>(0, total)(g);
        s0 = ok.back().second;
        for (auto& x : ok) {
          if (r < x.first) {
            s0 = x.second;
            break;
          }
          r -= x.first;
        }
      }
    }
    pr.start(main, file, "sim", ro.seed, s0);
    return run_exit_code(online::run_sim<W>(e, u, b0, s0, ast::atom(ast::names().kernel), prog, ro, sink));
  }
  pr.start(main, file, "env", ro.seed, nullptr);
  return run_exit_code(online::run_env<W>(e, u, b0, init.front().second, prog, ro, sink));
}

}  // namespace

int cmd_run(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")
      ("main", po::value<std::string>()->default_value("main"), "entry procedure")
      ("set", po::value<std::vector<std::string>>(), kSetHelp)
      ("world", po::value<std::string>()->default_value("sim"), "the real world: sim (a simulated world running the process models)")
      ("env", po::value<std::string>(), "the real world is an external process speaking JSON Lines on stdin/stdout")
      ("env-timeout", po::value<std::string>(), "with --env: end the run with status error when the environment is silent for S seconds while the program waits for it (or reads nothing while pgolog sends)")
      ("truth", po::value<std::string>(), "fix the true initial situation, e.g. 'fl=true,pa=false' (default: drawn from the prior)")
      ("seed", po::value<uint64_t>(), "random seed of the simulated world (default: from the clock; always printed)")
      ("clock", po::value<std::string>()->default_value("events"), "events: time jumps to the next event")
      ("tick", po::value<std::string>(), "tUpdate every DT seconds, as in the paper")
      ("realtime", "follow the wall clock")
      ("horizon", po::value<std::string>(), "end the run with status cut once time would pass T")
      ("max-steps", po::value<uint64_t>(), "end the run with status cut after N transitions")
      ("watch", po::value<std::vector<std::string>>(), "print bel(FORMULA) after every event; repeatable")
      ("particles", po::value<size_t>(), "keep the belief state as at most N weighted particles (resampled) instead of exactly")
      ("exact", "exact rational arithmetic of unbounded size: belief weights and numbers (fractions in the trace, bel_exact in JSON)")
      ("max-configs", po::value<uint64_t>(), "stop the run once more than N configurations are live at one time point; solve: stop with an error after N decision nodes (default 1000000), or once N configurations are live in a value's projection")
      ("format", po::value<std::string>()->default_value("text"), "output format: text (a human trace) or json (JSON Lines)")
      ("file", po::value<std::string>(), "input file");
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  int rc = parse_options("run", "FILE [options]\n\nOnline execution of the main program as a belief-based GOLOG_rp program.", opts, pos, args, vm);
  if (rc >= 0) return rc;
  if (!vm.count("file")) return usage_error("run", "no input file");
  std::string format = vm["format"].as<std::string>();
  if (format != "text" && format != "json") return usage_error("run", "--format must be text or json");
  if (vm["world"].as<std::string>() != "sim") return usage_error("run", "--world must be sim (use --env COMMAND for an external world)");
  online::RunOptions ro;
  ro.collect_min = 1024;
  std::string clock = vm["clock"].as<std::string>();
  if (clock != "events") return usage_error("run", "--clock must be events (or use --tick DT / --realtime)");
  if (vm.count("tick") && vm.count("realtime")) return usage_error("run", "--tick and --realtime exclude each other");
  if (vm.count("tick")) {
    std::string why;
    auto dt = support::Num::parse(vm["tick"].as<std::string>(), &why);
    if (!dt || dt->sign() <= 0)
      return usage_error("run", "--tick needs a positive number of seconds" +
                                        (dt ? std::string() : ": " + quote_number(vm["tick"].as<std::string>()) + " " + why));
    ro.clock = online::Clock::Tick;
    ro.tick = *dt;
  }
  if (vm.count("realtime")) ro.clock = online::Clock::Realtime;
  if (vm.count("horizon")) {
    std::string why;
    auto h = support::Num::parse(vm["horizon"].as<std::string>(), &why);
    if (!h) return usage_error("run", "--horizon needs a non-negative number: " + quote_number(vm["horizon"].as<std::string>()) + " " + why);
    ro.horizon = *h;
  }
  if (vm.count("max-steps")) ro.max_steps = vm["max-steps"].as<uint64_t>();
  if (vm.count("max-configs")) ro.max_configs = vm["max-configs"].as<uint64_t>();
  if (vm.count("particles")) {
    ro.particles = vm["particles"].as<size_t>();
    if (ro.particles == 0) return usage_error("run", "--particles needs N >= 1");
    if (vm.count("exact")) return usage_error("run", "--particles and --exact exclude each other");
  }
  if (vm.count("env")) ro.env_command = vm["env"].as<std::string>();
  if (vm.count("env-timeout")) {
    if (!vm.count("env")) return usage_error("run", "--env-timeout needs --env COMMAND");
    auto s = support::Num::parse(vm["env-timeout"].as<std::string>());
    if (!s || s->sign() <= 0 || !std::isfinite(s->to_double()))
      return usage_error("run", "--env-timeout needs a positive number of seconds");
    ro.env_timeout = s->to_double();
  }
  if (vm.count("env") && vm.count("truth")) return usage_error("run", "--truth is for the simulated world, not --env");
  ro.seed = vm.count("seed") ? vm["seed"].as<uint64_t>() : projection::clock_seed();
  std::string file = vm["file"].as<std::string>();
  std::string main = vm["main"].as<std::string>();

  support::set_exact_arithmetic(vm.count("exact") > 0);
  std::map<std::string, syntax::SynTerm> sets;  // --set: parameter values, checked when the file is loaded
  if (int src = read_sets_or_fail("run", vm, sets, format == "json"); src >= 0) return src;
  support::Diagnostics diags;
  domain::Domain d;
  d.param_overrides = sets;
  if (!load_and_check(file, main, check::CheckOptions::Rp::On, d, diags, ro.max_steps.has_value())) {
    if (format == "json") print_json_errors(diags);
    return kFail;
  }
  if (vm.count("watch"))
    for (auto& w : vm["watch"].as<std::vector<std::string>>()) {
      ast::T t;
      if (parse_cli_term("watch", w, d, t, diags)) ro.watch.push_back({w, t});  // a formula (check::check_watch)
    }
  std::vector<std::pair<ast::T, ast::T>> truth;
  semantics::Engine e(d);
  if (vm.count("truth") && !diags.has_errors()) {
    semantics::State s0 = semantics::make_state(d, support::Num(0), {});
    std::vector<ast::T> pairs;  // fluent = value, checked (check::check_truth)
    parse_cli_parts("truth", vm["truth"].as<std::string>(), d, pairs, diags);
    for (ast::T t : pairs) {
      try {
        ast::T key = t->arg(0)->is_atom() ? t->arg(0) : ast::compound(t->arg(0)->name, [&] {
          std::vector<ast::T> a;
          for (ast::T x : t->arg(0)->args()) a.push_back(e.value(x, s0));
          return a;
        }());
        truth.push_back({key, e.value(t->arg(1), s0)});
      } catch (const semantics::RuntimeError& err) {
        diags.error(err.loc, err.message);
      }
    }
  }
  if (diags.has_errors()) {
    print_diags(diags);
    if (format == "json") print_json_errors(diags);
    return kFail;
  }
  print_diags(diags);
  auto init = projection::initial_situations(e);
  if (init.error) {
    print_runtime_error(*init.error);
    if (format == "json") print_json_error(init.error->loc, init.error->message);
    return kFail;
  }
  ast::T prog = ast::atom(main);
  support::install_interrupt_handlers();  // from here on SIGINT/SIGTERM end the run cleanly
  if (vm.count("exact"))
    return do_run<support::Rational>(e, init.situations, prog, ro, truth, format == "json", file, main);
  return do_run<double>(e, init.situations, prog, ro, truth, format == "json", file, main);
}

}  // namespace pg::cli

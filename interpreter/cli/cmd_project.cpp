#include <fmt/format.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "ast/printer.hpp"
#include "cli/common.hpp"
#include "cli/json_number.hpp"
#include "cli/report_output.hpp"
#include "projection/initial.hpp"
#include "projection/report.hpp"
#include "projection/closed_loop.hpp"
#include "projection/sampling.hpp"
#include "support/format.hpp"

namespace pg::cli {

using projection::QuerySpec;
using projection::Report;

namespace {

}  // namespace

int cmd_project(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")
      ("main", po::value<std::string>()->default_value("main"), "entry procedure")
      ("query", po::value<std::vector<std::string>>(), "a query/2 name, a formula (probability) or a numeric expression (expected value); repeatable; default: every query/2 clause")
      ("horizon", po::value<std::string>(), "cut runs whose clock would pass T")
      ("max-steps", po::value<uint64_t>(), "cut runs longer than N transitions")
      ("exact", "exact rational arithmetic of unbounded size (numbers and probabilities); fractions printed too")
      ("samples", po::value<uint64_t>(), "Monte Carlo projection with N sampled runs (95% intervals; not with --exact)")
      ("seed", po::value<uint64_t>(), "random seed for --samples (default: from the clock; always printed)")
      ("threads", po::value<unsigned>()->default_value(1), "worker threads, 1 to 256: for --samples, or for exact projection one initial situation per task (same result for any K)")
      ("traces", po::value<size_t>(), "also print the K most probable runs, action by action")
      ("max-configs", po::value<uint64_t>(), "stop with an error once N configurations are live, or (solve) after N decision nodes (default 1000000)")
      ("no-merge", "enumerate runs without merging equal configurations (the naive method)")
      ("stats", "print configurations, transitions, merges, peak configurations, peak memory, seconds")
      ("format", po::value<std::string>()->default_value("text"), "output format: text or json")
      ("file", po::value<std::string>(), "input file");
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  int rc = parse_options("project", "FILE [options]\n\nProbabilistic projection (the paper's doPr) of the main program, from every initial situation.", opts, pos, args, vm);
  if (rc >= 0) return rc;
  if (!vm.count("file")) return usage_error("project", "no input file");
  std::string format = vm["format"].as<std::string>();
  if (format != "text" && format != "json") return usage_error("project", "--format must be text or json");
  bool exact = vm.count("exact") > 0;
  support::set_exact_arithmetic(exact);
  projection::Limits lim;
  if (vm.count("horizon")) {
    std::string why;
    auto h = support::Num::parse(vm["horizon"].as<std::string>(), &why);
    if (!h) return usage_error("project", "--horizon needs a non-negative number: " + quote_number(vm["horizon"].as<std::string>()) + " " + why);
    lim.horizon = *h;
  }
  if (vm.count("max-steps")) lim.max_steps = vm["max-steps"].as<uint64_t>();
  if (vm.count("max-configs")) lim.max_configs = vm["max-configs"].as<uint64_t>();
  if (vm.count("samples") && vm.count("no-merge")) return usage_error("project", "--samples and --no-merge exclude each other");
  if (vm.count("samples") && vm.count("exact"))
    return usage_error("project", "--samples and --exact exclude each other (sampling estimates are floating point)");
  if (vm.count("samples") && vm["samples"].as<uint64_t>() == 0) return usage_error("project", "--samples needs N >= 1");
  if (vm["threads"].as<unsigned>() == 0 || vm["threads"].as<unsigned>() > 256)
    return usage_error("project", "--threads needs K between 1 and 256");
  std::string file = vm["file"].as<std::string>();
  std::string main = vm["main"].as<std::string>();

  domain::Domain d;
  support::Diagnostics diags;
  // GOLOG_rp restrictions apply when the plan appeals to beliefs (closed loop).
  if (!load_and_check(file, main, check::CheckOptions::Rp::Belief, d, diags)) return kFail;
  bool closed = check::uses_belief(d, main);
  std::vector<QuerySpec> qs;
  if (vm.count("query")) {
    for (auto& qtext : vm["query"].as<std::vector<std::string>>()) {
      bool named = false;
      for (auto& q : d.queries)
        if (q.name == qtext) {
          qs.push_back({q.name, q.expr});
          named = true;
        }
      if (named) continue;
      ast::T t;
      if (parse_cli_term("query", qtext, d, t, diags)) qs.push_back({qtext, t});
    }
  } else {
    for (auto& q : d.queries) qs.push_back({q.name, q.expr});
  }
  if (diags.has_errors()) {
    print_diags(diags);
    return kFail;
  }
  print_diags(diags);  // warnings

  bool tty = isatty(2) != 0;
  bool progress_shown = false;
  lim.on_progress = [&](const support::Num& t, uint64_t live, double secs) {
    if (tty) {
      std::cerr << fmt::format("\rprojecting: model time {}, {} live configurations, {:.0f} s   ", t.to_string(), live, secs);
      progress_shown = true;
    } else if (secs > 10 && !progress_shown) {
      progress_shown = true;
      std::cerr << "pgolog project: note: still projecting after 10 s (model time " << t.to_string()
                << "); if the program can loop forever, give --horizon T or --max-steps N\n";
    }
  };
  if (!lim.horizon && !lim.max_steps && tty)
    lim.on_progress = [&, inner = lim.on_progress](const support::Num& t, uint64_t live, double secs) {
      inner(t, live, secs);
      if (secs > 10 && secs < 12.5)
        std::cerr << "\npgolog project: note: if the program can loop forever, give --horizon T or --max-steps N (Ctrl-C stops)\n";
    };
  bool solve_noted = false;
  lim.on_solve_progress = [&](uint64_t nodes, uint64_t hits, double secs) {
    if (tty) {
      std::cerr << fmt::format("\rsolving: {} decision nodes, {} memo hits, {:.0f} s   ", nodes, hits, secs);
      progress_shown = true;
    } else if (secs > 10 && !solve_noted) {
      solve_noted = true;
      std::cerr << "pgolog project: note: still solving after 10 s (" << nodes
                << " decision nodes); a shorter solve horizon, or --max-configs N, bounds it\n";
    }
  };
  semantics::Engine e(d);
  try {
    bool draw_priors = vm.count("samples") && !closed && d.initial_beliefs.empty() && !vm.count("traces");
    std::vector<std::pair<support::Num, semantics::State>> init;
    if (!draw_priors) init = projection::initial_situations(e);
    ast::T mainp = ast::atom(main);
    ast::T prog = d.has_processes() ? ast::compound("withPol", {ast::atom(ast::names().kernel), mainp}) : mainp;
    Report r;
    if (vm.count("samples")) {
      projection::SampleOptions so;
      so.samples = vm["samples"].as<uint64_t>();
      so.seed = vm.count("seed") ? vm["seed"].as<uint64_t>() : projection::clock_seed();
      so.threads = vm["threads"].as<unsigned>();
      so.closed_loop = closed;
      so.progress = isatty(2) != 0;
      so.draw_priors = draw_priors;
      r = projection::project_sampled(d, init, prog, lim, qs, so);
    } else if (!vm["threads"].defaulted() && !vm.count("no-merge")) {
      unsigned k = vm["threads"].as<unsigned>();
      r = exact ? projection::project_exact_threads<support::Rational>(d, init, prog, closed, lim, qs, k, true)
                : projection::project_exact_threads<double>(d, init, prog, closed, lim, qs, k, false);
    } else if (closed) {
      r = exact ? projection::project_closed_loop<support::Rational>(e, init, prog, lim, qs, vm.count("no-merge") > 0, true)
                : projection::project_closed_loop<double>(e, init, prog, lim, qs, vm.count("no-merge") > 0, false);
    } else {
      projection::PlainStepper st(e);
      std::vector<projection::Start> starts;
      for (auto& [w, s] : init) starts.push_back({w, projection::Config{prog, s, nullptr, 0}});
      bool naive = vm.count("no-merge") > 0;
      if (exact) {
        auto o = naive ? projection::project_naive<support::Rational>(st, starts, lim)
                       : projection::project_exact<support::Rational>(st, starts, lim);
        if (o.error) throw semantics::RuntimeError{o.error_loc, o.error_message};
        r = projection::make_report(e, o, qs, true, nullptr);
      } else {
        auto o = naive ? projection::project_naive<double>(st, starts, lim) : projection::project_exact<double>(st, starts, lim);
        if (o.error) throw semantics::RuntimeError{o.error_loc, o.error_message};
        r = projection::make_report(e, o, qs, false, nullptr);
      }
    }
    r.program = main;
    if (progress_shown && tty) std::cerr << "\r" << std::string(78, ' ') << "\r";
    std::vector<projection::Trace> traces;
    if (vm.count("traces")) {
      std::string err;
      support::Loc eloc;
      size_t k = vm["traces"].as<size_t>();
      if (closed) {
        belief::Updater<double> u(e);
        projection::ClosedStepper<double> st(e, u);
        auto starts = projection::closed_loop_starts(u, init, prog);
        traces = projection::most_probable_runs(st, starts, lim, k, exact, err, eloc);
      } else {
        projection::PlainStepper st(e);
        std::vector<projection::Start> starts;
        for (auto& [w, s] : init) starts.push_back({w, projection::Config{prog, s, nullptr, 0}});
        traces = projection::most_probable_runs(st, starts, lim, k, exact, err, eloc);
      }
      if (!err.empty()) throw semantics::RuntimeError{eloc, err};
    }
    auto time_json = [](const support::Num& t) -> nlohmann::ordered_json {
      return json_number(t);
    };
    if (format == "json") {
      nlohmann::ordered_json arr = nlohmann::ordered_json::array();
      for (auto& t : traces) {
        nlohmann::ordered_json x;
        x["probability"] = json_number(t.p);
        if (exact) x["exact"] = t.exact;
        x["status"] = t.status;
        x["initial"] = t.start_index + 1;
        nlohmann::ordered_json steps = nlohmann::ordered_json::array();
        for (auto& s : t.steps) steps.push_back({{"t", time_json(s.time)}, {"action", ast::show(s.action)}});
        x["actions"] = steps;
        arr.push_back(x);
      }
      print_json(r, exact, vm.count("stats") > 0, vm.count("traces") ? &arr : nullptr);
    } else {
      print_text(r, file, draw_priors ? 0 : init.size(), exact, vm.count("stats") > 0);
      if (vm.count("traces")) {
        std::cout << "most probable runs\n";
        size_t i = 0;
        for (auto& t : traces) {
          std::cout << fmt::format("  #{} p={}{} {} (initial situation {})\n", ++i, support::fmt_num(t.p),
                                   exact ? " (" + t.exact + ")" : "", t.status, t.start_index + 1);
          for (auto& s : t.steps) std::cout << fmt::format("      t={:<8} {}\n", s.time.to_string(), ast::show(s.action));
        }
      }
    }
  } catch (const semantics::RuntimeError& err) {
    std::cout.flush();
    print_runtime_error(err);
    return kFail;
  }
  return kOk;
}

}  // namespace pg::cli

#include <fmt/format.h>
#include <unistd.h>

#include <memory>

#include "cli/common.hpp"
#include "cli/json_error.hpp"
#include "cli/project_one.hpp"
#include "cli/project_output.hpp"
#include "grammar/parser.hpp"
#include "projection/sampling.hpp"

namespace pg::cli {

using projection::QuerySpec;

namespace {

// A number as syntax: a literal, or unary minus of one.
syntax::SynTerm number_syntax(const support::Num& n, support::Loc loc) {
  syntax::SynTerm lit;
  lit.kind = syntax::SynKind::Number;
  lit.name = (n.sign() < 0 ? -n : n).to_string();
  lit.loc = loc;
  if (n.sign() >= 0) return lit;
  syntax::SynTerm neg;
  neg.kind = syntax::SynKind::Compound;
  neg.name = "-";
  neg.args.push_back(lit);
  neg.loc = loc;
  return neg;
}

std::optional<support::Num> signed_number(std::string s) {
  bool neg = !s.empty() && s[0] == '-';
  if (neg) s = s.substr(1);
  auto n = support::Num::parse(s);
  if (n && neg) n = -*n;
  return n;
}

struct Sweep {
  std::string name;
  std::vector<std::pair<std::string, syntax::SynTerm>> values;  // (text, syntax)
};

// --sweep Name=LO:HI:STEP or Name=V1,V2,...; returns an exit code or -1.
int parse_sweep(const std::string& arg, Sweep& sw, support::Diagnostics& diags) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || !is_name(arg.substr(0, eq)))
    return usage_error("project", "--sweep needs Name=LO:HI:STEP or Name=V1,V2,..., got '" + arg + "'");
  sw.name = arg.substr(0, eq);
  std::string rest = arg.substr(eq + 1);
  if (rest.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    size_t b = 0;
    for (size_t i = 0; i <= rest.size(); ++i)
      if (i == rest.size() || rest[i] == ':') parts.push_back(rest.substr(b, i - b)), b = i + 1;
    std::optional<support::Num> lo, hi, step;
    if (parts.size() == 3) lo = signed_number(parts[0]), hi = signed_number(parts[1]), step = signed_number(parts[2]);
    if (!lo || !hi || !step)
      return usage_error("project", "--sweep " + sw.name + "=LO:HI:STEP needs three numbers, got '" + rest + "'");
    if (step->sign() <= 0) return usage_error("project", "--sweep: STEP must be positive, got '" + parts[2] + "'");
    if (*hi < *lo) return usage_error("project", "--sweep: HI must not be below LO in '" + rest + "'");
    uint32_t id = support::sources().add("<sweep>", "", rest);
    support::Loc loc{id, 1, 1, static_cast<uint32_t>(rest.size())};
    for (support::Num v = *lo; v <= *hi; v = v + *step) {
      if (sw.values.size() == 10000) return usage_error("project", "--sweep: more than 10000 values in '" + rest + "'");
      sw.values.push_back({v.to_string(), number_syntax(v, loc)});
    }
    return -1;
  }
  size_t b = 0;
  for (size_t i = 0; i <= rest.size(); ++i) {
    if (i < rest.size() && rest[i] != ',') continue;
    std::string v = rest.substr(b, i - b);
    b = i + 1;
    while (!v.empty() && v.front() == ' ') v.erase(v.begin());
    while (!v.empty() && v.back() == ' ') v.pop_back();
    if (v.empty()) return usage_error("project", "--sweep: an empty value in '" + rest + "'");
    syntax::SynTerm t;
    if (parse_value("sweep", v, t, diags)) sw.values.push_back({v, t});
  }
  return -1;
}

}  // namespace

int cmd_project(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")
      ("main", po::value<std::vector<std::string>>(), "entry procedure (default main); repeatable: several plans side by side, a column per plan")
      ("query", po::value<std::vector<std::string>>(), "a query/2 name, a formula (probability), a numeric expression (expected value), dist(E) or given(Q, G); repeatable; default: every query/2 clause")
      ("horizon", po::value<std::string>(), "cut runs whose clock would pass T")
      ("max-steps", po::value<uint64_t>(), "cut runs longer than N transitions")
      ("exact", "exact rational arithmetic of unbounded size (numbers and probabilities); fractions printed too")
      ("samples", po::value<uint64_t>(), "Monte Carlo projection with N sampled runs (95% intervals; not with --exact)")
      ("seed", po::value<uint64_t>(), "random seed for --samples (default: from the clock; always printed)")
      ("threads", po::value<unsigned>()->default_value(1), "worker threads, 1 to 256: for --samples, or for exact projection one initial situation per task (same result for any K)")
      ("traces", po::value<size_t>(), "also print K runs action by action: the K most probable, or with --samples the first K sampled runs")
      ("explain", "say where the mass that is not final went: blocked runs' waiting tests and impossible actions, cut runs' positions")
      ("set", po::value<std::vector<std::string>>(), kSetHelp)
      ("sweep", po::value<std::string>(), "Name=LO:HI:STEP or Name=V1,V2,...: project once per value of parameter Name (one table, a row per value)")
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
  ProjectOptions po;
  po.exact = vm.count("exact") > 0;
  support::set_exact_arithmetic(po.exact);
  po.no_merge = vm.count("no-merge") > 0;
  projection::Limits& lim = po.lim;
  if (vm.count("horizon")) {
    std::string why;
    auto h = support::Num::parse(vm["horizon"].as<std::string>(), &why);
    if (!h) return usage_error("project", "--horizon needs a non-negative number: " + quote_number(vm["horizon"].as<std::string>()) + " " + why);
    lim.horizon = *h;
  }
  if (vm.count("max-steps")) lim.max_steps = vm["max-steps"].as<uint64_t>();
  if (vm.count("max-configs")) lim.max_configs = vm["max-configs"].as<uint64_t>();
  lim.explain = vm.count("explain") > 0;
  if (vm.count("samples") && vm.count("no-merge")) return usage_error("project", "--samples and --no-merge exclude each other");
  if (vm.count("samples") && vm.count("exact"))
    return usage_error("project", "--samples and --exact exclude each other (sampling estimates are floating point)");
  if (vm.count("samples") && vm["samples"].as<uint64_t>() == 0) return usage_error("project", "--samples needs N >= 1");
  if (vm["threads"].as<unsigned>() == 0 || vm["threads"].as<unsigned>() > 256)
    return usage_error("project", "--threads needs K between 1 and 256");
  if (vm.count("samples")) po.samples = vm["samples"].as<uint64_t>();
  po.seed = vm.count("seed") ? vm["seed"].as<uint64_t>() : projection::clock_seed();
  po.threads = vm["threads"].as<unsigned>();
  po.threads_given = !vm["threads"].defaulted();
  if (vm.count("traces")) po.traces = vm["traces"].as<size_t>();
  po.progress = isatty(2) != 0;
  std::string file = vm["file"].as<std::string>();
  std::vector<std::string> mains = vm.count("main") ? vm["main"].as<std::vector<std::string>>() : std::vector<std::string>{"main"};
  for (size_t i = 0; i < mains.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (mains[i] == mains[j]) return usage_error("project", "--main " + mains[i] + " is given twice");

  // --set and --sweep: parameter values, checked when the file is loaded.
  support::Diagnostics diags;
  std::map<std::string, syntax::SynTerm> sets;
  if (int src = read_sets("project", vm, sets, diags); src >= 0) return src;
  std::optional<Sweep> sweep;
  if (vm.count("sweep")) {
    sweep.emplace();
    int src = parse_sweep(vm["sweep"].as<std::string>(), *sweep, diags);
    if (src >= 0) return src;
    if (sets.count(sweep->name)) return usage_error("project", "parameter '" + sweep->name + "' is both --set and --sweep");
  }
  if (diags.has_errors()) {
    print_diags(diags);
    if (format == "json") print_json_errors(diags);
    return kFail;
  }
  size_t nvalues = sweep ? sweep->values.size() : 1;
  if (file == "-" && nvalues * mains.size() > 1)
    return usage_error("project", "several --main or a --sweep read the file once per projection: give a file, not '-'");

  // Load and check once per (value, plan) before projecting anything, so
  // that a mistake in any of them stops the command before any output.
  struct Loaded {
    std::unique_ptr<domain::Domain> d;
    std::string main;
    std::optional<std::pair<std::string, std::string>> sweep;
    std::vector<QuerySpec> qs;
  };
  std::vector<Loaded> loaded;
  for (size_t vi = 0; vi < nvalues; ++vi)
    for (auto& main : mains) {
      Loaded l;
      l.d = std::make_unique<domain::Domain>();
      l.main = main;
      l.d->param_overrides = sets;
      if (sweep) {
        l.d->param_overrides[sweep->name] = sweep->values[vi].second;
        l.sweep = std::make_pair(sweep->name, sweep->values[vi].first);
      }
      support::Diagnostics ds;
      // GOLOG_rp restrictions apply when the plan appeals to beliefs (closed loop).
      if (!load_and_check(file, main, check::CheckOptions::Rp::Belief, *l.d, ds, lim.max_steps.has_value())) {
        if (format == "json") print_json_errors(ds);
        return kFail;
      }
      const domain::Domain& d = *l.d;
      if (vm.count("query")) {
        for (auto& qtext : vm["query"].as<std::vector<std::string>>()) {
          bool named = false;
          for (auto& q : d.queries)
            if (q.name == qtext) {
              l.qs.push_back({q.name, q.expr});
              named = true;
            }
          if (named) continue;
          ast::T t;
          support::Loc at;
          if (parse_cli_term("query", qtext, d, t, ds, false, &at)) l.qs.push_back({qtext, t, at});
        }
      } else {
        for (auto& q : d.queries) l.qs.push_back({q.name, q.expr});
      }
      if (ds.has_errors()) {
        print_diags(ds);
        if (format == "json") print_json_errors(ds);
        return kFail;
      }
      if (loaded.empty()) print_diags(ds);  // warnings, once
      loaded.push_back(std::move(l));
    }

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
  std::vector<ProjectCase> cases;
  for (auto& l : loaded) {
    ProjectCase c;
    c.main = l.main;
    c.sweep = l.sweep;
    for (auto& [name, p] : l.d->params) c.params.push_back({name, domain::param_text(p.value)});
    c.result = project_one(*l.d, l.main, l.qs, po);
    if (c.result.error) {
      const semantics::RuntimeError& err = *c.result.error;
      if (progress_shown && tty) std::cerr << "\r" << std::string(78, ' ') << "\r";
      print_runtime_error(err);
      if (format == "json") print_json_error(err.loc, err.message);
      if (loaded.size() > 1)
        std::cerr << "pgolog project: note: in the projection of '" << l.main << "'"
                  << (l.sweep ? " with " + l.sweep->first + "=" + l.sweep->second : std::string()) << "\n";
      return kFail;
    }
    cases.push_back(std::move(c));
  }
  if (progress_shown && tty) std::cerr << "\r" << std::string(78, ' ') << "\r";
  OutputOptions oo;
  oo.file = file;
  oo.exact = po.exact;
  oo.stats = vm.count("stats") > 0;
  oo.json = format == "json";
  oo.table = loaded.size() > 1 || sweep.has_value();
  print_cases(cases, oo);
  return kOk;
}

}  // namespace pg::cli

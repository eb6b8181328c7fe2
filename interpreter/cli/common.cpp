#include "cli/common.hpp"

#include <unistd.h>

#include <cstdlib>

#include "cli/json_error.hpp"
#include "cli/memory_limit.hpp"
#include "grammar/parser.hpp"
#include "support/utf8.hpp"

#ifndef PGOLOG_VERSION
#define PGOLOG_VERSION "dev"
#endif

namespace pg::cli {

bool colour_stderr() { return isatty(2) && !std::getenv("NO_COLOR"); }

void print_diags(support::Diagnostics& diags) {
  diags.sort();
  std::cerr << support::render_all(diags, colour_stderr());
  std::cerr.flush();
}

int usage_error(const std::string& cmd, const std::string& msg) {
  std::cerr << "pgolog" << (cmd.empty() ? "" : " " + cmd) << ": error: " << msg << "\n"
            << "Try 'pgolog" << (cmd.empty() ? "" : " " + cmd) << " --help'.\n";
  return kUsage;
}

std::string quote_number(const std::string& text) {
  return "'" + (text.size() > 40 ? text.substr(0, 40) + "..." : text) + "'";
}

bool load_domain(const std::vector<std::string>& files, domain::Domain& d, support::Diagnostics& diags) {
  domain::load_stdlib(d, diags);
  domain::LoadOptions opt;
  for (auto& f : files) domain::load_file(d, f, diags, opt);
  domain::finish(d);
  return !diags.has_errors();
}

bool load_and_check(const std::string& file, const std::string& main, check::CheckOptions::Rp rp, domain::Domain& d,
                    support::Diagnostics& diags, bool loops_cut) {
  if (!load_domain({file}, d, diags)) {
    print_diags(diags);
    return false;
  }
  check::CheckOptions co;
  co.main = main;
  co.require_main = true;
  co.rp = rp;
  co.loops = loops_cut ? check::CheckOptions::Loops::Off : check::CheckOptions::Loops::FromMain;
  check::check_domain(d, diags, co);
  return true;
}

namespace {

// The parts of "a=1,b=f(x,y)" between top-level commas: (offset, length).
std::vector<std::pair<size_t, size_t>> split_top(const std::string& s) {
  std::vector<std::pair<size_t, size_t>> out;
  int depth = 0;
  size_t begin = 0;
  for (size_t i = 0; i <= s.size(); ++i) {
    if (i < s.size() && (s[i] == '(' || s[i] == '[')) ++depth;
    if (i < s.size() && (s[i] == ')' || s[i] == ']')) --depth;
    if (i == s.size() || (s[i] == ',' && depth == 0)) {
      if (i > begin) out.push_back({begin, i - begin});
      begin = i + 1;
    }
  }
  return out;
}

// Points the locations of `t` in source `from` at source `to` (same columns).
void relocate(syntax::SynTerm& t, uint32_t from, uint32_t to) {
  if (t.loc.file == from) t.loc.file = to;
  for (auto& a : t.args) relocate(a, from, to);
}

// Parses one term of source `id`; when `shown` is set, the term and any
// parse error are located in source `shown` instead (the whole option,
// of which `id` holds one part at the same columns).
bool parse_located(uint32_t id, uint32_t shown, syntax::SynTerm& t, support::Diagnostics& diags) {
  support::Diagnostics parse;
  bool ok = syntax::parse_term(id, t, parse);
  for (auto d : parse.all()) {
    if (shown && d.loc.file == id) d.loc.file = shown;
    diags.add(d.severity, d.loc, d.message);
  }
  if (ok && shown) relocate(t, id, shown);
  return ok;
}

// Checks and lowers a parsed command-line term (see parse_cli_term).
bool check_cli_term(const std::string& what, syntax::SynTerm& t, const domain::Domain& d, ast::T& out,
                    support::Diagnostics& diags, bool as_program) {
  size_t before = diags.error_count();
  domain::substitute_params(d, t);
  if (as_program)
    check::check_program_term(d, t, false, diags);
  else if (what == "query")
    check::check_query(d, t, diags);
  else if (what == "watch")
    check::check_watch(d, t, diags);
  else if (what == "truth")
    check::check_truth(d, t, diags);
  else
    check::check_expression(d, t, diags);
  out = domain::lower_located(t, diags);
  return diags.error_count() == before;
}

}  // namespace

bool parse_cli_term(const std::string& what, const std::string& text, const domain::Domain& d, ast::T& out,
                    support::Diagnostics& diags, bool as_program, support::Loc* at) {
  uint32_t id = support::sources().add("<" + what + ">", "", text);
  if (at) *at = support::Loc{id, 1, 1, static_cast<uint32_t>(std::max<size_t>(text.size(), 1))};
  syntax::SynTerm t;
  if (!parse_located(id, 0, t, diags)) return false;
  return check_cli_term(what, t, d, out, diags, as_program);
}

bool parse_cli_parts(const std::string& what, const std::string& text, const domain::Domain& d,
                     std::vector<ast::T>& out, support::Diagnostics& diags) {
  uint32_t shown = support::sources().add("<" + what + ">", "", text);
  size_t before = diags.error_count();
  for (auto [off, len] : split_top(text)) {
    // The part alone at its columns (the rest blanked), located in the whole text.
    std::string part = std::string(off, ' ') + text.substr(off, len) + std::string(text.size() - off - len, ' ');
    uint32_t id = support::sources().add("<" + what + ">", "", part);
    syntax::SynTerm t;
    ast::T lowered;
    if (parse_located(id, shown, t, diags) && check_cli_term(what, t, d, lowered, diags, false)) out.push_back(lowered);
  }
  return diags.error_count() == before;
}

void print_runtime_error(const semantics::RuntimeError& e) {
  support::Diagnostics ds;
  ds.error(e.loc, e.message);
  print_diags(ds);
}

int parse_options(const std::string& cmd, const std::string& usage, const po::options_description& opts,
                  const po::positional_options_description& pos, const std::vector<std::string>& args,
                  po::variables_map& vm) {
  // Every argument can reach JSON output (names, formulas as given, file
  // names): only UTF-8 is accepted.
  for (size_t i = 0; i < args.size(); ++i)
    if (size_t bad = support::invalid_utf8_at(args[i]); bad != std::string::npos)
      return usage_error(cmd, "argument " + std::to_string(i + 1) + " is not valid UTF-8 (" +
                                  support::describe_byte(args[i], bad) + " at byte " + std::to_string(bad + 1) +
                                  "): '" + support::quote_prefix(args[i]) + "'");
  // Counts and seeds are unsigned: "-5" would wrap around to 2^64 - 5.
  static const char* const kCounts[] = {"threads", "samples", "seed", "max-steps", "max-configs", "traces", "particles"};
  for (size_t i = 0; i < args.size(); ++i) {
    for (const char* c : kCounts) {
      std::string opt = std::string("--") + c;
      std::string value;
      if (args[i] == opt && i + 1 < args.size())
        value = args[i + 1];
      else if (args[i].rfind(opt + "=", 0) == 0)
        value = args[i].substr(opt.size() + 1);
      else
        continue;
      if (!value.empty() && value[0] == '-')
        return usage_error(cmd, opt + " needs a non-negative integer, got '" + value + "'");
    }
  }
  // Every command takes --max-memory (memory_limit.hpp) and --version.
  po::options_description common;
  common.add_options()("max-memory", po::value<std::string>(),
                       "memory ceiling, e.g. 4G or 512M (default: 3/4 of physical memory); exhausting it is a clear "
                       "'out of memory' error instead of the OS killing pgolog")
                      ("version", "print pgolog's version and exit");
  po::options_description all;
  all.add(opts).add(common);
  try {
    // No abbreviations: "--hor" is not silently "--horizon".
    int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    po::store(po::command_line_parser(args).options(all).positional(pos).style(style).run(), vm);
    if (vm.count("help")) {
      po::options_description visible("Options");  // without the positional FILE
      for (auto& o : opts.options())
        if (o->long_name() != "file") visible.add(o);
      for (auto& o : common.options()) visible.add(o);
      std::cout << "Usage: pgolog " << cmd << " " << usage << "\n\n" << visible << "\n";
      return kOk;
    }
    if (vm.count("version")) {
      std::cout << "pgolog " << PGOLOG_VERSION << "\n";
      return kOk;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    return usage_error(cmd, e.what());
  }
  uint64_t ceiling = default_memory_ceiling();
  if (vm.count("max-memory")) {
    auto size = parse_size(vm["max-memory"].as<std::string>());
    if (!size) return usage_error(cmd, "--max-memory needs a size such as 4G, 512M or 100000K");
    ceiling = *size;
  }
  apply_memory_ceiling(ceiling);
  return -1;
}

bool is_name(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// Parses a value given on the command line (for --set or --sweep) into syntax.
bool parse_value(const std::string& what, const std::string& text, syntax::SynTerm& out, support::Diagnostics& diags) {
  uint32_t id = support::sources().add("<" + what + ">", "", text);
  return syntax::parse_term(id, out, diags);
}

int read_sets(const std::string& cmd, const po::variables_map& vm, std::map<std::string, syntax::SynTerm>& sets,
              support::Diagnostics& diags) {
  if (!vm.count("set")) return -1;
  for (auto& a : vm["set"].as<std::vector<std::string>>()) {
    auto eq = a.find('=');
    if (eq == std::string::npos || !is_name(a.substr(0, eq)))
      return usage_error(cmd, "--set needs Name=V (a parameter name and a value), got '" + a + "'");
    std::string name = a.substr(0, eq);
    if (sets.count(name)) return usage_error(cmd, "--set " + name + " is given twice");
    syntax::SynTerm t;
    if (parse_value("set", a.substr(eq + 1), t, diags)) sets[name] = t;
  }
  return -1;
}

int read_sets_or_fail(const std::string& cmd, const po::variables_map& vm, std::map<std::string, syntax::SynTerm>& sets,
                      bool json) {
  support::Diagnostics diags;
  if (int rc = read_sets(cmd, vm, sets, diags); rc >= 0) return rc;
  if (!diags.has_errors()) return -1;
  print_diags(diags);
  if (json) print_json_errors(diags);
  return kFail;
}

}  // namespace pg::cli

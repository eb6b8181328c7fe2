// Shared pieces of the subcommands: loading and checking a domain, printing
// diagnostics, usage errors. Only cli/ writes to stdout and stderr.
#pragma once
#include <boost/program_options.hpp>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "check/checker.hpp"
#include "domain/domain.hpp"
#include "semantics/engine.hpp"
#include "support/diagnostics.hpp"

namespace pg::cli {

namespace po = boost::program_options;

constexpr int kOk = 0, kFail = 1, kUsage = 2;

bool colour_stderr();
void print_diags(support::Diagnostics& diags);
// Prints "pgolog CMD: error: MSG" and the help hint; returns kUsage.
int usage_error(const std::string& cmd, const std::string& msg);
// A number given on the command line, quoted for a message ('1e400'; a long
// one cut after 40 characters).
std::string quote_number(const std::string& text);

// Loads the stdlib and the files, finishes the domain. Prints diagnostics.
bool load_domain(const std::vector<std::string>& files, domain::Domain& d, support::Diagnostics& diags);
// Loads `file` and checks it with `main` as the entry procedure (required).
// Returns false when loading failed (diagnostics printed); check problems are
// left in `diags` for the caller to add to and print. `loops_cut`: runs are
// cut after N steps (no warnings for loops that never wait).
bool load_and_check(const std::string& file, const std::string& main, check::CheckOptions::Rp rp, domain::Domain& d,
                    support::Diagnostics& diags, bool loops_cut = false);
// Parses a formula/expression given on the command line (named `what`:
// query, watch and truth get their option's checks, check/checker.hpp).
// `at`: set to the whole text's location (<what>:1:1).
bool parse_cli_term(const std::string& what, const std::string& text, const domain::Domain& d, ast::T& out,
                    support::Diagnostics& diags, bool as_program = false, support::Loc* at = nullptr);
// Parses the comma-separated parts of an option's text ('fl=true,pa=false',
// commas inside brackets do not count) like parse_cli_term, each located in
// the whole text; `out` receives the parts that parsed and checked. False
// when any part had an error.
bool parse_cli_parts(const std::string& what, const std::string& text, const domain::Domain& d,
                     std::vector<ast::T>& out, support::Diagnostics& diags);
// Prints a runtime error as a diagnostic.
void print_runtime_error(const semantics::RuntimeError& e);

// Parses `args` into `vm`; returns -1 to continue, else an exit code (help printed, or usage error).
int parse_options(const std::string& cmd, const std::string& usage, const po::options_description& opts,
                  const po::positional_options_description& pos, const std::vector<std::string>& args,
                  po::variables_map& vm);

int cmd_check(const std::vector<std::string>& args);
int cmd_project(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_repl(const std::vector<std::string>& args);
int cmd_policy(const std::vector<std::string>& args);

// A lowercase name as a parameter or query name is written (--set, --sweep).
bool is_name(const std::string& s);
// Parses a value given on the command line (for --set or --sweep) into
// syntax, in a pseudo file named after the option (<set>, <sweep>).
bool parse_value(const std::string& what, const std::string& text, syntax::SynTerm& out, support::Diagnostics& diags);
// --set Name=V, repeatable (project, run, policy): the parameter values in
// `sets`, for Domain::param_overrides (checked when the file is loaded;
// a value that does not parse is a diagnostic in `diags`). Returns an exit
// code (a usage error), or -1.
int read_sets(const std::string& cmd, const po::variables_map& vm, std::map<std::string, syntax::SynTerm>& sets,
              support::Diagnostics& diags);
// read_sets, and a value that does not parse printed (also as JSON with
// `json`) as exit 1: an exit code, or -1.
int read_sets_or_fail(const std::string& cmd, const po::variables_map& vm, std::map<std::string, syntax::SynTerm>& sets,
                      bool json);
inline constexpr const char* kSetHelp =
    "Name=V: give parameter Name (a param/2 clause) the value V; repeatable";

}  // namespace pg::cli

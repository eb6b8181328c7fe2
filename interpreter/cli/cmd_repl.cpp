// pgolog repl [FILE...]: an interactive session on a domain's beliefs
// (CLI.md, REPL section; docs/repl.md). The session is in repl_session.hpp
// (its commands in repl_commands.hpp, its model in repl_model.hpp), the
// terminal in repl_terminal.hpp.
#include <unistd.h>

#include <cstdlib>

#include "cli/common.hpp"
#include "cli/repl_session.hpp"
#include "cli/repl_terminal.hpp"
#include "grammar/parser.hpp"
#include "support/utf8.hpp"

namespace pg::cli {

namespace {

// ~/.pgolog_history, moved by PGOLOG_HISTORY (empty: no history).
std::string history_path() {
  if (const char* h = std::getenv("PGOLOG_HISTORY")) return h;
  const char* home = std::getenv("HOME");
  if (!home || !*home) return "";
  return std::string(home) + "/.pgolog_history";
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

// One history entry for a (possibly multi-line) input: its lines joined.
std::string history_entry(const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    size_t nl = text.find('\n', i);
    std::string line = text.substr(i, nl == std::string::npos ? std::string::npos : nl - i);
    size_t b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b != std::string::npos) {
      if (!out.empty()) out += ' ';
      out.append(line, b, e - b + 1);
    }
    if (nl == std::string::npos) break;
    i = nl + 1;
  }
  return out;
}

}  // namespace

int cmd_repl(const std::vector<std::string>& args) {
  po::options_description opts("Options");
  opts.add_options()("help,h", "show this help")("set", po::value<std::vector<std::string>>(), kSetHelp)(
      "file", po::value<std::vector<std::string>>(), "files to load");
  po::positional_options_description pos;
  pos.add("file", -1);
  po::variables_map vm;
  int rc = parse_options("repl",
                         "[FILE...]\n\nInteractive session on the loaded domain's beliefs: bel(F). do(A). "
                         "observe(reply(Id, V)). time(T). belief. project(P). run(P). and clauses; :help lists "
                         "the meta commands. Reads a script when standard input is not a terminal.",
                         opts, pos, args, vm);
  if (rc >= 0) return rc;
  std::vector<std::string> files;
  if (vm.count("file")) files = vm["file"].as<std::vector<std::string>>();
  std::map<std::string, syntax::SynTerm> sets;  // --set: checked when the files are loaded
  if (int src = read_sets_or_fail("repl", vm, sets, false); src >= 0) return src;

  const bool interactive = isatty(0) != 0;
  repl::Session session(interactive && colour_stderr(), interactive);
  if (!session.start(files, sets)) return kFail;
  repl::LineReader reader(interactive, interactive ? history_path() : "");
  if (interactive) {
    repl::install_sigint_handler();
    std::cout << session.banner() << "\n";
  }
  reader.set_completions(session.completion_names());

  int status = kOk;
  std::string buf;
  syntax::InputScanner scanner;  // completeness of buf, line by line (linear)
  // Hands the complete input in buf to the session, and starts a new one.
  auto submit = [&]() {
    reader.add_history(history_entry(buf));
    if (!session.handle(buf)) status = kFail;
    buf.clear();
    scanner.clear();
  };
  for (;;) {
    std::string line;
    auto st = reader.read(buf.empty() ? "pgolog> " : "   ...> ", line);
    if (st == repl::LineReader::Status::Interrupted) {
      buf.clear();
      scanner.clear();
      continue;
    }
    if (st == repl::LineReader::Status::Line && support::invalid_utf8_at(line) != std::string::npos) {
      // A NUL byte or ill-formed UTF-8: the input so far is handled at once,
      // so the error points at the byte and nothing waits for more lines.
      buf += line;
      buf += '\n';
      submit();
      continue;
    }
    if (st == repl::LineReader::Status::Eof) {
      if (!blank(buf) && !session.handle(buf)) status = kFail;  // reports the missing '.'
      if (interactive) std::cout << "\n";
      break;
    }
    if (buf.empty()) {
      size_t b = line.find_first_not_of(" \t\r");
      if (b == std::string::npos || line[b] == '%') continue;
      if (line[b] == ':') {
        reader.add_history(history_entry(line));
        if (!session.handle(line)) status = kFail;
        if (session.quit_requested()) break;
        reader.set_completions(session.completion_names());
        continue;
      }
    }
    buf += line;
    buf += '\n';
    scanner.add(line);
    scanner.add("\n");
    if (!scanner.complete()) continue;
    submit();
    reader.set_completions(session.completion_names());
  }
  std::cout.flush();
  return interactive ? kOk : status;
}

}  // namespace pg::cli

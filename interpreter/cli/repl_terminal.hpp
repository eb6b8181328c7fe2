// Reading the REPL's input: libedit on a terminal (line editing, history,
// tab completion of names), plain line reading otherwise.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace pg::cli::repl {

// Installs the SIGINT handler of an interactive session: Ctrl-C cancels the
// current input (the line reader returns Interrupted) instead of ending pgolog.
void install_sigint_handler();

class LineReader {
 public:
  enum class Status { Line, Eof, Interrupted };
  // interactive: stdin is a terminal (prompt, editing). history_path: "" = no history.
  LineReader(bool interactive, const std::string& history_path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Reads one line (without its newline), showing `prompt` when interactive.
  Status read(const std::string& prompt, std::string& line);
  // Adds a complete input to the history (and saves the history file).
  void add_history(const std::string& entry);
  // Names offered by Tab (meta commands are always offered after ':').
  void set_completions(std::vector<std::string> names);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pg::cli::repl

#include "cli/repl_terminal.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

#ifdef PGOLOG_HAVE_LIBEDIT
#include <histedit.h>
#endif

namespace pg::cli::repl {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_sigint(int) { g_interrupted = 1; }

bool take_interrupt() {
  bool r = g_interrupted != 0;
  g_interrupted = 0;
  return r;
}

const std::vector<std::string>& meta_names() {
  static const std::vector<std::string> m = {":load", ":reload", ":reset", ":help", ":quit", ":exact", ":seed", ":format", ":undo", ":watch", ":unwatch"};
  return m;
}

}  // namespace

void install_sigint_handler() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked read returns EINTR
  sigaction(SIGINT, &sa, nullptr);
}

struct LineReader::Impl {
  bool interactive = false;
  std::string history_path;
  std::string prompt;
  std::vector<std::string> names;
#ifdef PGOLOG_HAVE_LIBEDIT
  EditLine* el = nullptr;
  History* hist = nullptr;
  HistEvent ev{};
#endif
};

#ifdef PGOLOG_HAVE_LIBEDIT
namespace {

LineReader::Impl* impl_of(EditLine* el) {
  void* p = nullptr;
  el_get(el, EL_CLIENTDATA, &p);
  return static_cast<LineReader::Impl*>(p);
}

char* prompt_fn(EditLine* el) { return const_cast<char*>(impl_of(el)->prompt.c_str()); }

// Ctrl-C while editing (the terminal's ISIG is off in edit mode, so it
// arrives as a key): end the line and mark the input as cancelled.
unsigned char cancel_fn(EditLine*, int) {
  g_interrupted = 1;
  return CC_NEWLINE;
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Tab: completes the name before the cursor to the longest common prefix of
// the matching names; lists them when that adds nothing.
unsigned char complete_fn(EditLine* el, int) {
  LineReader::Impl* im = impl_of(el);
  const LineInfo* li = el_line(el);
  const char* p = li->cursor;
  while (p > li->buffer && word_char(p[-1])) --p;
  const std::vector<std::string>* pool = &im->names;
  if (p > li->buffer && p[-1] == ':') {
    const char* q = li->buffer;
    while (q < p - 1 && std::isspace(static_cast<unsigned char>(*q))) ++q;
    if (q == p - 1) {
      --p;
      pool = &meta_names();
    }
  }
  std::string prefix(p, li->cursor);
  if (prefix.empty() || std::isdigit(static_cast<unsigned char>(prefix[0]))) return CC_ERROR;
  std::vector<std::string> m;
  for (auto& n : *pool)
    if (n.compare(0, prefix.size(), prefix) == 0) m.push_back(n);
  if (m.empty()) return CC_ERROR;
  std::string common = m[0];
  for (auto& n : m) {
    size_t k = 0;
    while (k < common.size() && k < n.size() && common[k] == n[k]) ++k;
    common.resize(k);
  }
  if (common.size() > prefix.size()) {
    std::string add = common.substr(prefix.size());
    if (m.size() == 1 && pool == &meta_names()) add += " ";
    el_insertstr(el, add.c_str());
    return CC_REFRESH;
  }
  if (m.size() == 1) return CC_NORM;
  std::string list = "\n";
  for (auto& n : m) list += n + "  ";
  list += "\n";
  std::fputs(list.c_str(), stdout);
  std::fflush(stdout);
  return CC_REDISPLAY;
}

}  // namespace
#endif

LineReader::LineReader(bool interactive, const std::string& history_path) : impl_(std::make_unique<Impl>()) {
  impl_->interactive = interactive;
  impl_->history_path = interactive ? history_path : "";
#ifdef PGOLOG_HAVE_LIBEDIT
  if (!interactive) return;
  Impl* im = impl_.get();
  im->el = el_init("pgolog", stdin, stdout, stderr);
  if (!im->el) return;
  el_set(im->el, EL_CLIENTDATA, static_cast<void*>(im));
  el_set(im->el, EL_EDITOR, "emacs");
  el_set(im->el, EL_PROMPT, prompt_fn);
  im->hist = history_init();
  if (im->hist) {
    history(im->hist, &im->ev, H_SETSIZE, 1000);
    history(im->hist, &im->ev, H_SETUNIQUE, 1);
    if (!im->history_path.empty()) history(im->hist, &im->ev, H_LOAD, im->history_path.c_str());
    el_set(im->el, EL_HIST, history, im->hist);
  }
  el_set(im->el, EL_ADDFN, "pgolog-complete", "complete a procedure, fluent or action name", complete_fn);
  el_set(im->el, EL_BIND, "^I", "pgolog-complete", nullptr);
  el_set(im->el, EL_SETTY, "-d", "-isig", nullptr);
  el_set(im->el, EL_ADDFN, "pgolog-cancel", "cancel the current input", cancel_fn);
  el_set(im->el, EL_BIND, "^C", "pgolog-cancel", nullptr);
  el_source(im->el, nullptr);  // ~/.editrc, if any
#endif
}

LineReader::~LineReader() {
#ifdef PGOLOG_HAVE_LIBEDIT
  if (impl_->el) el_end(impl_->el);
  if (impl_->hist) history_end(impl_->hist);
#endif
}

LineReader::Status LineReader::read(const std::string& prompt, std::string& line) {
  take_interrupt();  // a Ctrl-C while a command ran is not meant for this input
  line.clear();
#ifdef PGOLOG_HAVE_LIBEDIT
  if (impl_->el) {
    impl_->prompt = prompt;
    int count = 0;
    errno = 0;
    const char* s = el_gets(impl_->el, &count);
    if (take_interrupt() || (!s && count < 0 && errno == EINTR)) {
      el_reset(impl_->el);
      std::fputs("\n", stdout);
      std::fflush(stdout);
      return Status::Interrupted;
    }
    if (!s || count <= 0) return Status::Eof;
    line = s;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    return Status::Line;
  }
#endif
  if (impl_->interactive) {
    std::cout << prompt;
    std::cout.flush();
  }
  if (!std::getline(std::cin, line)) {
    if (take_interrupt()) {
      std::cin.clear();
      std::cout << "\n";
      return Status::Interrupted;
    }
    if (!line.empty()) return Status::Line;  // last line without a newline
    return Status::Eof;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return Status::Line;
}

void LineReader::add_history(const std::string& entry) {
#ifdef PGOLOG_HAVE_LIBEDIT
  if (!impl_->hist) return;
  history(impl_->hist, &impl_->ev, H_ENTER, entry.c_str());
  if (!impl_->history_path.empty()) history(impl_->hist, &impl_->ev, H_SAVE, impl_->history_path.c_str());
#else
  (void)entry;
#endif
}

void LineReader::set_completions(std::vector<std::string> names) { impl_->names = std::move(names); }

}  // namespace pg::cli::repl

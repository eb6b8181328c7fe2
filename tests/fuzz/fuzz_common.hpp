// Shared pieces of the libFuzzer targets (tests/fuzz, docs/fuzzing.md): the
// prelude parsed once per process, an input loaded into a fresh domain, and
// a large stack for the work (as pgolog's main gives it).
#pragma once
#include <pthread.h>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "domain/domain.hpp"
#include "grammar/parser.hpp"
#include "support/diagnostics.hpp"
#include "support/source.hpp"

namespace pg {
const std::vector<std::pair<std::string_view, std::string_view>>& stdlib_sources();  // generated
}

namespace pg::fuzz {

// The embedded stdlib, parsed once: loading it into a domain is then a copy.
inline const std::vector<std::vector<syntax::SynTerm>>& prelude() {
  static const std::vector<std::vector<syntax::SynTerm>> p = [] {
    std::vector<std::vector<syntax::SynTerm>> out;
    support::Diagnostics diags;
    for (auto& [name, text] : stdlib_sources()) {
      uint32_t id = support::sources().add(std::string(name), "", std::string(text));
      out.push_back(syntax::parse_file(id, diags));
    }
    if (diags.has_errors()) __builtin_trap();  // the prelude itself must parse
    return out;
  }();
  return p;
}

// Loads the prelude and `text` (as the file "<fuzz>") into `d`, finished.
// Includes resolve relative to the working directory. True without errors.
inline bool load_input(domain::Domain& d, const std::string& text, support::Diagnostics& diags) {
  domain::LoadOptions opt;
  for (auto& clauses : prelude()) domain::load_clauses(d, clauses, "", diags, opt);
  uint32_t id = support::sources().add("<fuzz>", "", text);
  domain::load_clauses(d, syntax::parse_file(id, diags), "", diags, opt);
  domain::finish(d);
  return !diags.has_errors();
}

// Runs fn on a thread with a 512 MiB stack (reserved lazily), like pgolog's
// main: deep but legal recursion must not look like a crash. The thread is
// made once and kept: creating one per input (and ASan's shadow work for its
// stack) cost more than most inputs.
class BigStackThread {
 public:
  BigStackThread() {
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, size_t(512) << 20);
    if (pthread_create(&th_, &attr, &BigStackThread::loop, this) != 0) __builtin_trap();
    pthread_attr_destroy(&attr);
  }
  // Runs fn on the thread and waits for it.
  void run(const std::function<void()>& fn) {
    std::unique_lock<std::mutex> lk(m_);
    job_ = &fn;
    cv_.notify_all();
    cv_.wait(lk, [this] { return job_ == nullptr; });
  }

 private:
  static void* loop(void* self) {
    auto* t = static_cast<BigStackThread*>(self);
    std::unique_lock<std::mutex> lk(t->m_);
    for (;;) {
      t->cv_.wait(lk, [t] { return t->job_ != nullptr; });
      lk.unlock();
      (*t->job_)();
      lk.lock();
      t->job_ = nullptr;
      t->cv_.notify_all();
    }
  }
  pthread_t th_;
  std::mutex m_;
  std::condition_variable cv_;
  const std::function<void()>* job_ = nullptr;
};

inline void on_big_stack(const std::function<void()>& fn) {
  static BigStackThread* t = new BigStackThread;  // never destroyed: it waits for work until exit
  t->run(fn);
}

}  // namespace pg::fuzz

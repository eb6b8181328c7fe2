// pgolog: the command-line entry point. Runs the real work on a large stack
// (1 GiB, reserved lazily) so that deeply nested programs give errors, not
// crashes: the main thread switches to it with swapcontext. Earlier this was
// a second thread, which cost start-up time for nothing (a clone, a malloc
// arena of its own, the join); sanitizer builds keep the thread, since ASan
// does not follow a stack switch without annotations.
#include <pthread.h>
#include <sys/mman.h>
#include <ucontext.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/common.hpp"
#include "cli/memory_limit.hpp"

namespace {

const char* kHelp =
    "pgolog - an interpreter for pGOLOG and GOLOG_rp (Grosskreutz & Lakemeyer)\n"
    "\n"
    "Usage: pgolog COMMAND [options]\n"
    "\n"
    "Commands:\n"
    "  check FILE...      parse and statically check a domain\n"
    "  project FILE       probabilistic projection (doPr) of the main program\n"
    "  run FILE           online execution of a belief-based GOLOG_rp program\n"
    "  policy FILE        the optimal policy of a plan with solve\n"
    "  repl [FILE...]     interactive session on a domain's beliefs\n"
    "\n"
    "Every command takes --help. Exit codes: 0 success, 1 the program or model\n"
    "failed (parse, check or runtime error), 2 bad command-line usage.\n";

struct Args {
  std::vector<std::string> argv;
  int rc = 0;
};

int real_main(const std::vector<std::string>& argv) {
  using namespace pg::cli;
  if (argv.size() < 2) {
    std::cerr << kHelp;
    return kUsage;
  }
  const std::string& cmd = argv[1];
  std::vector<std::string> rest(argv.begin() + 2, argv.end());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kHelp;
    return kOk;
  }
  if (cmd == "--version") {
    std::cout << "pgolog " << PGOLOG_VERSION << "\n";
    return kOk;
  }
  if (cmd == "check") return cmd_check(rest);
  if (cmd == "project") return cmd_project(rest);
  if (cmd == "run") return cmd_run(rest);
  if (cmd == "repl") return cmd_repl(rest);
  if (cmd == "policy") return cmd_policy(rest);
  return usage_error("", "unknown command '" + cmd + "' (expected check, project, run, policy or repl)");
}

void* thread_main(void* p) {
  auto* a = static_cast<Args*>(p);
  try {
    a->rc = real_main(a->argv);
  } catch (const std::bad_alloc&) {
    std::string ceiling = pg::cli::memory_ceiling_text();
    std::cerr << "pgolog: error: out of memory" << (ceiling.empty() ? "" : " (the memory ceiling is " + ceiling + ", --max-memory SIZE)")
              << "; try --max-configs N to stop earlier, or --samples N\n";
    a->rc = 1;
  } catch (const pg::semantics::RuntimeError& e) {
    pg::cli::print_runtime_error(e);
    a->rc = 1;
  } catch (const std::exception& e) {
    std::cerr << "pgolog: internal error: " << e.what() << "\n";
    a->rc = 1;
  }
  std::cout.flush();
  return nullptr;
}

constexpr size_t kStackSize = size_t(1) << 30;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PGOLOG_STACK_THREAD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define PGOLOG_STACK_THREAD 1
#endif
#endif

#ifdef PGOLOG_STACK_THREAD
void run_on_large_stack(Args& a) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, kStackSize);
  pthread_t th;
  if (pthread_create(&th, &attr, thread_main, &a) != 0)
    thread_main(&a);
  else
    pthread_join(th, nullptr);
}
#else
ucontext_t g_caller, g_worker;
Args* g_args = nullptr;
void worker_entry() { thread_main(g_args); }  // returns to g_caller (uc_link)

void run_on_large_stack(Args& a) {
  // Reserved, not committed (MAP_NORESERVE); the lowest page is a guard, as
  // for a thread's stack.
  void* stack = mmap(nullptr, kStackSize, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (stack == MAP_FAILED || mprotect(stack, 4096, PROT_NONE) != 0 || getcontext(&g_worker) != 0) {
    thread_main(&a);
    return;
  }
  g_worker.uc_stack.ss_sp = stack;
  g_worker.uc_stack.ss_size = kStackSize;
  g_worker.uc_link = &g_caller;
  g_args = &a;
  makecontext(&g_worker, worker_entry, 0);
  if (swapcontext(&g_caller, &g_worker) != 0) thread_main(&a);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  Args a;
  a.argv.assign(argv, argv + argc);
  run_on_large_stack(a);
  return a.rc;
}

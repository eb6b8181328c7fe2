// pgolog: the command-line entry point. Runs the real work on a large stack
// so that deeply nested programs give errors, not crashes.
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
    std::cout.flush();  // what was printed (a run's buffered events) before the error
    std::string ceiling = pg::cli::memory_ceiling_text();
    std::cerr << "pgolog: error: out of memory" << (ceiling.empty() ? "" : " (the memory ceiling is " + ceiling + ", --max-memory SIZE)")
              << "; try --max-configs N to stop earlier, or --samples N\n";
    a->rc = 1;
  } catch (const pg::semantics::RuntimeError& e) {
    std::cout.flush();
    pg::cli::print_runtime_error(e);
    a->rc = 1;
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "pgolog: internal error: " << e.what() << "\n";
    a->rc = 1;
  }
  std::cout.flush();
  return nullptr;
}

// The work runs on the main thread, switched to a stack of its own
// (makecontext), rather than on a second thread: glibc's malloc serves a
// second thread from an arena that grows a page at a time (an mprotect
// call each), the main thread from the heap, which grows 128 KiB at a
// time. Under AddressSanitizer, which does not follow switched stacks, and
// if the stack cannot be mapped, a thread as before.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSwitchStacks = false;
#elif defined(__has_feature)
constexpr bool kSwitchStacks = !__has_feature(address_sanitizer);
#else
constexpr bool kSwitchStacks = true;
#endif
constexpr size_t kStack = size_t(1) << 30;  // 1 GiB, reserved lazily
constexpr size_t kGuard = size_t(1) << 16;  // unmapped below it: an overflow faults

ucontext_t g_main_ctx, g_work_ctx;
Args* g_args = nullptr;

void context_main() { thread_main(g_args); }

bool run_on_own_stack(Args& a) {
  if (!kSwitchStacks) return false;
  void* mem = mmap(nullptr, kStack + kGuard, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE | MAP_STACK, -1, 0);
  if (mem == MAP_FAILED) return false;
  if (mprotect(mem, kGuard, PROT_NONE) != 0 || getcontext(&g_work_ctx) != 0) {
    munmap(mem, kStack + kGuard);
    return false;
  }
  g_work_ctx.uc_stack.ss_sp = static_cast<char*>(mem) + kGuard;
  g_work_ctx.uc_stack.ss_size = kStack;
  g_work_ctx.uc_link = &g_main_ctx;  // back here when context_main returns
  g_args = &a;
  makecontext(&g_work_ctx, context_main, 0);
  return swapcontext(&g_main_ctx, &g_work_ctx) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  a.argv.assign(argv, argv + argc);
  if (run_on_own_stack(a)) return a.rc;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, kStack);
  pthread_t th;
  if (pthread_create(&th, &attr, thread_main, &a) != 0) {
    thread_main(&a);
  } else {
    pthread_join(th, nullptr);
  }
  return a.rc;
}

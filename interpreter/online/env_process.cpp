#include "online/env_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "support/interrupt.hpp"

namespace pg::online {

namespace {

using Clock = std::chrono::steady_clock;

// Milliseconds left until `deadline` for poll (-1: no deadline), at least 0.
int left_ms(std::optional<Clock::time_point> deadline) {
  if (!deadline) return -1;
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(left);
}

std::optional<Clock::time_point> deadline_of(int timeout_ms) {
  if (timeout_ms < 0) return std::nullopt;
  return Clock::now() + std::chrono::milliseconds(timeout_ms);
}

}  // namespace

bool EnvProcess::start(const std::string& cmd, std::string& err) {
  // Close-on-exec: a child gets only its own two ends (as 0 and 1), never
  // the pipes of another child, which would keep that one's input open.
  int in[2], out[2];
  if (pipe2(in, O_CLOEXEC) != 0) {
    err = "cannot create pipes";
    return false;
  }
  if (pipe2(out, O_CLOEXEC) != 0) {
    close(in[0]);
    close(in[1]);
    err = "cannot create pipes";
    return false;
  }
  // Signals are blocked across fork until the child has reset its handlers:
  // a SIGTERM sent to the group at once (stop(true) right after start) must
  // end the child, not run our handler in it.
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  pid_ = fork();
  if (pid_ < 0) {
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    for (int fd : {in[0], in[1], out[0], out[1]}) close(fd);
    err = "cannot start the environment";
    return false;
  }
  if (pid_ == 0) {
    setpgid(0, 0);  // its own process group: stopping it stops what sh started
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    // dup2 clears close-on-exec on the copy; an end that already is 0 or 1
    // (our own stdin/stdout were closed) keeps its number and loses the flag.
    auto onto = [](int fd, int target) {
      if (fd == target) fcntl(fd, F_SETFD, 0);
      else dup2(fd, target);
    };
    onto(in[0], 0);
    onto(out[1], 1);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid_, pid_);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  close(in[0]);
  close(out[1]);
  to_ = in[1];
  from_ = out[0];
  fcntl(to_, F_SETFL, fcntl(to_, F_GETFL) | O_NONBLOCK);
  fcntl(from_, F_SETFL, fcntl(from_, F_GETFL) | O_NONBLOCK);
  signal(SIGPIPE, SIG_IGN);
  return true;
}

bool EnvProcess::fill() {
  char tmp[65536];
  while (!buf_.full()) {
    ssize_t got = read(from_, tmp, sizeof tmp);
    if (got > 0) {
      buf_.append(tmp, static_cast<size_t>(got));
      if (static_cast<size_t>(got) < sizeof tmp) return true;
      continue;
    }
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
    eof_ = true;
    return false;
  }
  return true;
}

EnvProcess::Io EnvProcess::send(const std::string& line, int timeout_ms) {
  if (to_ < 0) return Io::Closed;
  std::string l = line + "\n";
  const char* p = l.data();
  size_t n = l.size();
  auto deadline = deadline_of(timeout_ms);
  while (n > 0) {
    ssize_t w = write(to_, p, n);
    if (w > 0) {
      p += w;
      n -= static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) {
      if (support::interrupt_signal()) return Io::Interrupted;
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return Io::Closed;  // EPIPE: it closed its input
    // The pipe is full: wait until it drains, reading the environment
    // meanwhile, but no more than a maximum line's worth (memory stays bounded;
    // an environment that writes more without reading then waits too).
    pollfd pf[3] = {{to_, POLLOUT, 0}, {eof_ || buf_.full() ? -1 : from_, POLLIN, 0}, {support::interrupt_fd(), POLLIN, 0}};
    int wait = left_ms(deadline);
    if (deadline && wait == 0) return Io::Timeout;
    int pr = poll(pf, 3, wait);
    if (support::interrupt_signal()) return Io::Interrupted;
    if (pr == 0) return Io::Timeout;
    if (pr < 0) continue;
    if (pf[1].revents) fill();
    if (pf[0].revents & (POLLERR | POLLHUP)) return Io::Closed;
  }
  return Io::Ok;
}

EnvProcess::Io EnvProcess::read_line(std::string& line, int timeout_ms) {
  auto deadline = deadline_of(timeout_ms);
  for (;;) {
    if (support::interrupt_signal()) return Io::Interrupted;
    LineBuffer::Got g = eof_ ? buf_.rest(line) : buf_.next(line);
    if (g == LineBuffer::Got::Line) return Io::Ok;
    if (g == LineBuffer::Got::TooLong) return Io::TooLong;
    if (eof_ || from_ < 0) return Io::Eof;  // from_ < 0: stopped, nothing more can come
    int wait = left_ms(deadline);
    if (deadline && wait == 0) return Io::Timeout;
    pollfd pf[2] = {{from_, POLLIN, 0}, {support::interrupt_fd(), POLLIN, 0}};
    int pr = poll(pf, 2, wait);
    if (pr == 0) return Io::Timeout;
    if (pr < 0) continue;
    if (pf[0].revents) fill();
  }
}

bool EnvProcess::alive() {
  if (!reaped_ && waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return kill(-pid_, 0) == 0;
}

bool EnvProcess::wait_gone(int ms) {
  for (int i = 0; i < ms / 25; ++i) {
    if (!alive()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  return !alive();
}

std::optional<std::string> EnvProcess::ended(int wait_ms, bool& failed, int& exit_code) {
  for (int i = 0; pid_ > 0 && !reaped_; ++i) {
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      reaped_ = true;
      break;
    }
    if (i * 10 >= wait_ms) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!reaped_) return std::nullopt;
  exit_code = -1;
  if (WIFEXITED(status_)) {
    exit_code = WEXITSTATUS(status_);
    failed = exit_code != 0;
    return "exited with status " + std::to_string(exit_code);
  }
  failed = true;
  if (WIFSIGNALED(status_)) return "was killed by " + support::signal_text(WTERMSIG(status_));
  return "ended abnormally";
}

void EnvProcess::stop(bool at_once) {
  if (pid_ <= 0) return;
  if (to_ >= 0) close(to_);
  to_ = -1;
  // Process group pgid = pid: what sh started goes too.
  if (at_once || !wait_gone(500)) {
    kill(-pid_, SIGTERM);
    if (!wait_gone(1000)) kill(-pid_, SIGKILL);
  }
  if (!reaped_) waitpid(pid_, &status_, 0);
  reaped_ = true;
  pid_ = -1;
  if (from_ >= 0) close(from_);
  from_ = -1;
}

}  // namespace pg::online

#include "molar/experiments/isolation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>

namespace molar::experiments {

std::string signal_name(int s) {
  switch (s) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGXCPU:
      return "SIGXCPU";
    case SIGTRAP:
      return "SIGTRAP";
    case SIGPIPE:
      return "SIGPIPE";
    default:
      return "signal " + std::to_string(s);
  }
}

namespace {

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

}  // namespace

IsolatedRun run_isolated(const std::function<int(std::string&)>& job, const IsolationLimits& limits) {
  IsolatedRun run;
  int fds[2];
  if (::pipe(fds) != 0) return run;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return run;
  }
  if (pid == 0) {
    // Child: limit, run, send, and leave with _exit (no atexit handlers, no parent destructors).
    ::close(fds[0]);
    // A child whose parent dies (a killed grid worker, Ctrl-C) dies with it rather than running on.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (limits.memory_mb > 0) {
      rlimit rl{};
      rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(limits.memory_mb) << 20;
      ::setrlimit(RLIMIT_AS, &rl);
    }
    std::string payload;
    int code = 70;
    try {
      code = job(payload) & 0xFF;
    } catch (const std::exception& e) {
      payload = e.what();
      code = 70;
    } catch (...) {
      payload = "unknown exception";
      code = 70;
    }
    write_all(fds[1], payload);
    ::close(fds[1]);
    // exit_group directly, not exit or _exit: the child must run no atexit handler and no
    // LeakSanitizer exit-time check (it would report the parent's heap, copied by fork, and turn
    // every isolated run into a failure under ASan).
    ::syscall(SYS_exit_group, code);
    ::_exit(code);
  }
  ::close(fds[1]);
  // Parent: read until the child closes the pipe (it exited or died) or the deadline passes.
  bool timed_out = false;
  char buf[65536];
  for (;;) {
    int wait_ms = -1;
    if (limits.timeout_seconds > 0) {
      const double left = limits.timeout_seconds -
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (left <= 0) {
        timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(left * 1000.0) + 1;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;  // the deadline check above decides
    const ssize_t got = ::read(fds[0], buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    run.payload.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  run.peak_rss_bytes = static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (timed_out) {
    run.end = IsolatedRun::End::timeout;
  } else if (WIFSIGNALED(status)) {
    run.end = IsolatedRun::End::crashed;
    run.signal = WTERMSIG(status);
    run.signal_name = signal_name(run.signal);
  } else {
    run.end = IsolatedRun::End::returned;
    run.exit_code = WEXITSTATUS(status);
  }
  return run;
}

}  // namespace molar::experiments

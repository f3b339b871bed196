// Running the gripsim executable from hardening tests: fork/exec with a deadline,
// stderr captured, so that a crash, a hang and an exit code are told apart.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace gripsim::testing {

struct ProcessResult {
  bool exited = false;     // exited normally (else killed by a signal)
  int code = -1;           // exit code when exited
  int signal = 0;          // the signal when not exited
  bool timed_out = false;  // killed by us at the deadline
  std::string err;         // everything it wrote to stderr
  double wall_s = 0;
};

struct ProcessOptions {
  double timeout_s = 30;
  long file_size_limit_bytes = -1;  // RLIMIT_FSIZE in the child (a "full disk"), -1: none
  std::string stdout_path = "/dev/null";
  std::string cwd;                  // empty: ours
};

// Runs argv[0] with argv; never uses a shell, so arguments need no quoting.
inline ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& o = {}) {
  ProcessResult r;
  int pipefd[2];
  if (pipe(pipefd) != 0) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // our own process group: a timeout kills the child's children too
    dup2(pipefd[1], STDERR_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    const int out = open(o.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) dup2(out, STDOUT_FILENO);
    const int in = open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, STDIN_FILENO);
    if (!o.cwd.empty() && chdir(o.cwd.c_str()) != 0) _exit(127);
    if (o.file_size_limit_bytes >= 0) {
      struct rlimit lim {};
      lim.rlim_cur = lim.rlim_max = static_cast<rlim_t>(o.file_size_limit_bytes);
      setrlimit(RLIMIT_FSIZE, &lim);
      signal(SIGXFSZ, SIG_IGN);  // writes beyond the limit fail with EFBIG instead of killing
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(pipefd[1]);
  fcntl(pipefd[0], F_SETFL, O_NONBLOCK);
  int status = 0;
  bool reaped = false;
  char buf[4096];
  while (true) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > o.timeout_s && !r.timed_out) {
      r.timed_out = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
    }
    struct pollfd p {pipefd[0], POLLIN, 0};
    poll(&p, 1, 20);
    ssize_t n;
    bool eof = false;
    while ((n = read(pipefd[0], buf, sizeof buf)) > 0) r.err.append(buf, static_cast<size_t>(n));
    if (n == 0) eof = true;
    if (!reaped && waitpid(pid, &status, WNOHANG) == pid) reaped = true;
    if (reaped && eof) break;
    if (reaped && r.timed_out) break;
  }
  close(pipefd[0]);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) {
    r.exited = true;
    r.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  return r;
}

// A contract-conforming bad-input report: exactly one line "gripsim: error: <where>: <what>".
inline bool isOneLineError(const std::string& err) {
  if (err.rfind("gripsim: error: ", 0) != 0) return false;
  const auto nl = err.find('\n');
  return nl == err.size() - 1;
}

}  // namespace gripsim::testing

#include "reporting/gnuplot.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "reporting/format.h"

namespace tb::reporting {
namespace fs = std::filesystem;
namespace {

// What the child reports through the close-on-exec pipe when it cannot exec: the step and errno.
struct StartFailure {
  int step;  // 0 chdir, 1 log, 2 stdin, 3 exec
  int err;
};

std::string Describe(const StartFailure& f, const std::vector<std::string>& argv, const ProcessOptions& o) {
  const char* what[] = {"cannot enter directory ", "cannot open log file ", "cannot open /dev/null", "cannot run "};
  std::string s = what[f.step];
  if (f.step == 0) s += o.dir;
  if (f.step == 1) s += o.log;
  if (f.step == 3) s += argv[0];
  return s + ": " + std::strerror(f.err);
}

// Only async-signal-safe calls between fork and exec: everything is prepared before the fork.
[[noreturn]] void Child(const std::string& exe, char* const* args, const ProcessOptions& o, int report_fd) {
  auto fail = [report_fd](int step) {
    const StartFailure f{step, errno};
    [[maybe_unused]] const ssize_t n = ::write(report_fd, &f, sizeof f);
    ::_exit(127);
  };
  if (!o.dir.empty() && ::chdir(o.dir.c_str()) != 0) fail(0);
  const int in = ::open("/dev/null", O_RDONLY);
  if (in < 0 || ::dup2(in, 0) < 0) fail(2);
  if (!o.log.empty()) {
    const int log = ::open(o.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log < 0 || ::dup2(log, 1) < 0 || ::dup2(log, 2) < 0) fail(1);
  } else if (o.stderr_to_stdout) {
    ::dup2(1, 2);
  }
  ::execv(exe.c_str(), args);
  fail(3);
  ::_exit(127);  // not reached: fail() exits
}

}  // namespace

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

ProcessResult RunProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
  ProcessResult r;
  if (argv.empty() || argv[0].empty()) {
    r.message = "no program to run";
    return r;
  }
  const std::string exe = argv[0].find('/') != std::string::npos ? argv[0] : FindOnPath(argv[0]);
  if (exe.empty()) {
    r.status = ProcessStatus::kNotFound;
    r.message = argv[0] + " not found on PATH";
    return r;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    r.message = std::string("cannot run ") + argv[0] + ": pipe: " + std::strerror(errno);
    return r;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.message = std::string("cannot run ") + argv[0] + ": fork: " + std::strerror(errno);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return r;
  }
  if (pid == 0) {
    ::close(pipe_fd[0]);
    Child(exe, args.data(), options, pipe_fd[1]);
  }
  ::close(pipe_fd[1]);
  StartFailure failure{};
  ssize_t got;
  do {
    got = ::read(pipe_fd[0], &failure, sizeof failure);  // returns 0 once the exec closed the pipe
  } while (got < 0 && errno == EINTR);
  ::close(pipe_fd[0]);

  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(options.timeout_s);
  int wstatus = 0;
  bool timed_out = false;
  for (;;) {
    const pid_t w = ::waitpid(pid, &wstatus, options.timeout_s > 0 ? WNOHANG : 0);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      r.message = std::string("waiting for ") + argv[0] + ": " + std::strerror(errno);
      return r;
    }
    if (w == 0) {
      if (Clock::now() >= deadline) {
        ::kill(pid, SIGKILL);
        timed_out = true;
        while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
        }
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  if (got == static_cast<ssize_t>(sizeof failure)) {
    r.status = ProcessStatus::kNotStarted;
    r.message = Describe(failure, argv, options);
  } else if (timed_out) {
    r.status = ProcessStatus::kTimedOut;
    r.message = argv[0] + " timed out after " + General(options.timeout_s, 6) + " s (killed)";
  } else if (WIFEXITED(wstatus)) {
    r.status = ProcessStatus::kExited;
    r.exit_code = WEXITSTATUS(wstatus);
    if (r.exit_code != 0) r.message = argv[0] + " failed (exit status " + std::to_string(r.exit_code) + ")";
  } else {
    r.status = ProcessStatus::kSignalled;
    r.message = argv[0] + " ended by signal " + std::to_string(WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0);
  }
  return r;
}

PlotResult RunGnuplot(const GnuplotRun& run) {
  PlotResult p;
  ProcessOptions o = run.process;
  o.dir = run.dir;
  p.process = RunProcess({"gnuplot", run.script}, o);  // messages name "gnuplot", not its full path
  if (p.process.status == ProcessStatus::kNotFound) {
    p.status = PlotStatus::kMissing;
    p.message = "gnuplot not found on PATH (install gnuplot-nox)";
    return p;
  }
  if (!p.process.ok()) {
    p.message = p.process.message;
    return p;
  }
  std::error_code ec;
  if (!run.png.empty() && !fs::exists(fs::path(run.dir) / run.png, ec)) {
    p.message = "gnuplot did not make " + run.png;
    return p;
  }
  p.status = PlotStatus::kOk;
  return p;
}

}  // namespace tb::reporting

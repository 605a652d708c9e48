// The one way the testbed runs gnuplot: found on PATH, started with an argument vector (fork + execv,
// no shell: a script name with spaces, quotes or ';' is one argument, never a command), inside the
// directory whose relative paths the script uses, with a time limit.
//
// gnuplot missing is no error: the result says so (kMissing, "gnuplot not found on PATH (install
// gnuplot-nox)") and each report writes its .gp script and data anyway and says that no PNG was made.
#pragma once

#include <string>
#include <vector>

namespace tb::reporting {

// The first executable regular file `name` in a directory of $PATH; "" if none (or PATH is unset).
std::string FindOnPath(const std::string& name);

enum class ProcessStatus {
  kExited,      // it ran and exited: see exit_code
  kNotFound,    // the program is not on PATH
  kNotStarted,  // fork, chdir, opening the log or exec failed (message says which)
  kTimedOut,    // killed (SIGKILL) after the time limit
  kSignalled,   // ended by a signal
};

struct ProcessResult {
  ProcessStatus status = ProcessStatus::kNotStarted;
  int exit_code = -1;  // with kExited
  std::string message;
  bool ok() const { return status == ProcessStatus::kExited && exit_code == 0; }
};

struct ProcessOptions {
  std::string dir;                // working directory of the child; "" = ours
  std::string log;                // "": stdout and stderr are ours; else both go to this file (relative to dir)
  bool stderr_to_stdout = false;  // with log "": the child's stderr goes to our stdout
  double timeout_s = 120;         // <= 0: no limit
};

// Runs argv[0] (a path, or a name looked up on PATH) with argv as its arguments and waits for it.
// stdin is /dev/null. Never throws for a failure of the child: the result says what happened.
ProcessResult RunProcess(const std::vector<std::string>& argv, const ProcessOptions& options);

struct GnuplotRun {
  std::string dir;         // where gnuplot runs (the script's relative paths resolve there)
  std::string script;      // the script, relative to dir (or absolute)
  std::string png;         // if not "": the file (relative to dir) the script must have made for success
  ProcessOptions process;  // process.dir is set to dir
};

enum class PlotStatus { kOk, kMissing, kFailed };

struct PlotResult {
  PlotStatus status = PlotStatus::kFailed;
  ProcessResult process;
  // "" on success; else "gnuplot not found on PATH (install gnuplot-nox)", "gnuplot failed (exit status
  // N)", "gnuplot did not make P", "gnuplot timed out after S s", or why it could not start.
  std::string message;
  bool ok() const { return status == PlotStatus::kOk; }
};

PlotResult RunGnuplot(const GnuplotRun& run);

}  // namespace tb::reporting

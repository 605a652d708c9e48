// Running the testbed binary (TB_TESTBED_EXE) as a child process from tests: spawn with stdin from
// /dev/null and stdout/stderr to files, wait, read files back.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "tests/test_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace tb::testing {

// Starts `args` (args[0] = the program's path) with stdin from /dev/null and stdout/stderr to files.
inline pid_t SpawnProgram(const std::vector<std::string>& args, const std::filesystem::path& out,
                          const std::filesystem::path& err) {
  REQUIRE_FALSE(args.empty());
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  return pid;
}

// The testbed binary (TB_TESTBED_EXE) with `args`.
inline pid_t SpawnTestbed(const std::vector<std::string>& args, const std::filesystem::path& out,
                          const std::filesystem::path& err) {
  std::vector<std::string> full{TB_TESTBED_EXE};
  full.insert(full.end(), args.begin(), args.end());
  return SpawnProgram(full, out, err);
}

// Exit code, or -signal if killed by one.
inline int WaitExit(pid_t pid) {
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline CliResult RunTestbed(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  CliResult r;
  r.code = WaitExit(SpawnTestbed(args, out, err));
  r.out = ReadBytes(out);
  r.err = ReadBytes(err);
  return r;
}

// cup_small.yaml (2 layouts x 3 grasps) written to dir/name with an absolute scene path, its
// execution line replaced by `execution` and an `extra` top-level line added (a "layouts: " line
// replaces the file's own).
inline std::filesystem::path CupSmallScenario(const std::filesystem::path& dir, const std::string& name,
                                              const std::string& extra = "",
                                              const std::string& execution = "{hold_time: 0.3}") {
  std::string text = ReadBytes(std::filesystem::path(TB_SOURCE_DIR) / "tests" / "data" / "cup_small.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("scene: ../../models/scenes/cup.xml\n",
          "scene: " + (std::filesystem::path(TB_SOURCE_DIR) / "models" / "scenes" / "cup.xml").string() + "\n");
  std::string added = extra;
  if (added.rfind("layouts: ", 0) == 0) {  // cup_small sets layouts: replace its line
    replace("layouts: 2\n", added);
    added.clear();
  }
  replace("execution: {hold_time: 0.3}\n", "execution: " + execution + "\n" + added);
  std::filesystem::path f = dir / name;
  WriteBytes(f, text);
  return f;
}

}  // namespace tb::testing

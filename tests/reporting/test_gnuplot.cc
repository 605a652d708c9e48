#include <sys/stat.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "reporting/gnuplot.h"
#include "tests/test_files.h"
#include "tests/test_scratch.h"

namespace tb::testing {
namespace {

namespace fs = std::filesystem;
using namespace tb::reporting;

// Sets PATH for one scope.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() {
    if (had_)
      ::setenv("PATH", old_.c_str(), 1);
    else
      ::unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

// A directory with an executable "gnuplot" shell script of the given body, and a working directory.
struct FakeGnuplot {
  fs::path bin, work;
  FakeGnuplot(const std::string& name, const std::string& body) {
    const fs::path root = ScratchRoot() / ("gnuplot_" + name);
    fs::remove_all(root);
    bin = root / "bin";
    work = root / "work dir";  // a space in the working directory too
    fs::create_directories(bin);
    fs::create_directories(work);
    {
      std::ofstream s(bin / "gnuplot");
      s << "#!/bin/sh\n" << body << "\n";
    }
    fs::permissions(bin / "gnuplot", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  }
  std::string Path() const { return bin.string() + ":/usr/bin:/bin"; }
};

TEST_CASE("RunGnuplot passes the script name as one argument, never through a shell", "[reporting][gnuplot]") {
  // The stand-in records its argument count and arguments, one per line, in its working directory.
  FakeGnuplot fake("argv", "printf '%s\\n' \"$#\" \"$@\" > args.txt");
  const ScopedPath path(fake.Path());
  const std::string script = "my plot; touch pwned $(touch subst) 'q'.gp";
  const PlotResult r = RunGnuplot({fake.work.string(), script, "", {}});
  REQUIRE(r.ok());
  CHECK(r.message.empty());
  CHECK(tb::testing::ReadBytes(fake.work / "args.txt") == "1\n" + script + "\n");
  CHECK_FALSE(fs::exists(fake.work / "pwned"));
  CHECK_FALSE(fs::exists(fake.work / "subst"));
  CHECK_FALSE(fs::exists(fs::current_path() / "pwned"));
}

TEST_CASE("RunGnuplot without gnuplot on PATH reports it missing", "[reporting][gnuplot]") {
  const fs::path empty = ScratchRoot() / "gnuplot_empty_path";
  fs::create_directories(empty);
  const ScopedPath path(empty.string());
  const PlotResult r = RunGnuplot({empty.string(), "x.gp", "x.png", {}});
  CHECK(r.status == PlotStatus::kMissing);
  CHECK(r.message == "gnuplot not found on PATH (install gnuplot-nox)");
  CHECK(FindOnPath("gnuplot").empty());
}

TEST_CASE("RunGnuplot reports gnuplot's exit status and a PNG it did not make", "[reporting][gnuplot]") {
  SECTION("non-zero exit") {
    FakeGnuplot fake("exit3", "exit 3");
    const ScopedPath path(fake.Path());
    const PlotResult r = RunGnuplot({fake.work.string(), "x.gp", "x.png", {}});
    CHECK(r.status == PlotStatus::kFailed);
    CHECK(r.process.exit_code == 3);
    CHECK(r.message == "gnuplot failed (exit status 3)");
  }
  SECTION("exit 0 without the PNG") {
    FakeGnuplot fake("nopng", "exit 0");
    const ScopedPath path(fake.Path());
    const PlotResult r = RunGnuplot({fake.work.string(), "x.gp", "x.png", {}});
    CHECK(r.status == PlotStatus::kFailed);
    CHECK(r.message == "gnuplot did not make x.png");
  }
  SECTION("exit 0 with the PNG") {
    FakeGnuplot fake("png", "touch x.png");
    const ScopedPath path(fake.Path());
    CHECK(RunGnuplot({fake.work.string(), "x.gp", "x.png", {}}).ok());
  }
}

TEST_CASE("RunGnuplot kills a gnuplot that runs past the time limit", "[reporting][gnuplot]") {
  FakeGnuplot fake("hang", "exec sleep 30");
  const ScopedPath path(fake.Path());
  GnuplotRun run{fake.work.string(), "x.gp", "", {}};
  run.process.timeout_s = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const PlotResult r = RunGnuplot(run);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.status == PlotStatus::kFailed);
  CHECK(r.process.status == ProcessStatus::kTimedOut);
  CHECK(r.message == "gnuplot timed out after 0.3 s (killed)");
  CHECK(took < 10.0);
}

TEST_CASE("RunGnuplot's log option catches stdout and stderr, relative to the directory", "[reporting][gnuplot]") {
  FakeGnuplot fake("log", "echo out; echo err >&2");
  const ScopedPath path(fake.Path());
  GnuplotRun run{fake.work.string(), "x.gp", "", {}};
  run.process.log = "x.log";
  REQUIRE(RunGnuplot(run).ok());
  CHECK(tb::testing::ReadBytes(fake.work / "x.log") == "out\nerr\n");
}

TEST_CASE("RunProcess says why a program could not start", "[reporting][gnuplot]") {
  ProcessOptions o;
  o.dir = (ScratchRoot() / "no such dir").string();
  const ProcessResult r = RunProcess({"/bin/true"}, o);
  CHECK(r.status == ProcessStatus::kNotStarted);
  CHECK_THAT(r.message, Catch::Contains("cannot enter directory") && Catch::Contains("no such dir"));
  const ProcessResult nf = RunProcess({"tb-no-such-program-xyz"}, {});
  CHECK(nf.status == ProcessStatus::kNotFound);
}

TEST_CASE("The real gnuplot makes a PNG from a script whose name has spaces, quotes and a semicolon",
          "[reporting][gnuplot]") {
  if (FindOnPath("gnuplot").empty()) {
    WARN("gnuplot is not installed (scripts/setup.sh installs gnuplot-nox): nothing to check");
    return;
  }
  const fs::path dir = ScratchRoot() / "gnuplot_real" / "a dir; with 'quotes'";
  fs::remove_all(dir.parent_path());
  fs::create_directories(dir);
  {
    std::ofstream s(dir / "plot; x.gp");
    s << "set terminal png size 200,100\nset output 'plot; x.png'\nplot x\n";
  }
  const PlotResult r = RunGnuplot({dir.string(), "plot; x.gp", "plot; x.png", {}});
  INFO(r.message);
  CHECK(r.ok());
  CHECK(fs::file_size(dir / "plot; x.png") > 0);
}

}  // namespace
}  // namespace tb::testing

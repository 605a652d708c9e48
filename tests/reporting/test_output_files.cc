#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "reporting/output_files.h"
#include "tests/test_files.h"
#include "tests/test_scratch.h"

namespace tb::testing {
namespace {

namespace fs = std::filesystem;
using namespace tb::reporting;

fs::path Fresh(const std::string& name) {
  fs::path d = ScratchRoot() / ("output_files_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.insert(e.path().filename().string());
  return n;
}

TEST_CASE("WriteFileAtomic replaces a file whole and leaves no temporary", "[reporting][output_files]") {
  const fs::path d = Fresh("atomic");
  const fs::path f = d / "table.csv";
  tb::testing::WriteBytes(f, "old\n");
  WriteFileAtomic(f.string(), "new,1\n");
  CHECK(tb::testing::ReadBytes(f) == "new,1\n");
  CHECK(Names(d) == std::set<std::string>{"table.csv"});
}

TEST_CASE("WriteFileAtomic that cannot rename into place removes its temporary", "[reporting][output_files]") {
  const fs::path d = Fresh("atomic_fail");
  const fs::path target = d / "report.md";
  fs::create_directories(target / "inside");  // a non-empty directory where the file should go
  CHECK_THROWS_WITH(WriteFileAtomic(target.string(), "text"), Catch::Contains(target.string()));
  CHECK(fs::is_directory(target / "inside"));
  CHECK(Names(d) == std::set<std::string>{"report.md"});
}

TEST_CASE("OutputFiles commits all files or none", "[reporting][output_files]") {
  const fs::path d = Fresh("set");
  SECTION("all written") {
    OutputFiles out;
    out.Add((d / "a.csv").string(), "a\n");
    out.Add((d / "sub" / "b.md").string(), "# b\n");
    out.Commit();
    CHECK(tb::testing::ReadBytes(d / "a.csv") == "a\n");
    CHECK(tb::testing::ReadBytes(d / "sub" / "b.md") == "# b\n");
    CHECK(Names(d) == std::set<std::string>{"a.csv", "sub"});
  }
  SECTION("one unwritable file: nothing appears, no temporaries stay") {
    tb::testing::WriteBytes(d / "a.csv", "previous\n");
    tb::testing::WriteBytes(d / "blocker", "a file where a directory is needed");
    OutputFiles out;
    out.Add((d / "a.csv").string(), "a\n");
    out.Add((d / "blocker" / "b.md").string(), "# b\n");
    CHECK_THROWS_WITH(out.Commit(), Catch::Contains((d / "blocker" / "b.md").string()));
    CHECK(tb::testing::ReadBytes(d / "a.csv") == "previous\n");
    CHECK(Names(d) == std::set<std::string>{"a.csv", "blocker"});
  }
}

TEST_CASE("StagedDirectory publishes a finished directory in one step", "[reporting][output_files]") {
  const fs::path parent = Fresh("staged");
  const fs::path out = parent / "report";
  {
    StagedDirectory stage(out.string(), "report.md");
    CHECK(stage.out() == out);
    CHECK(stage.path().parent_path() == parent);
    CHECK(stage.path().filename().string().rfind(".report.tmp-", 0) == 0);
    tb::testing::WriteBytes(stage.path() / "report.md", "first\n");
    CHECK_FALSE(fs::exists(out));  // nothing visible before Publish
    stage.Publish();
  }
  CHECK(tb::testing::ReadBytes(out / "report.md") == "first\n");
  {
    StagedDirectory stage((out.string() + "/"), "report.md");  // a trailing slash names the same directory
    tb::testing::WriteBytes(stage.path() / "report.md", "second\n");
    stage.Publish();
  }
  CHECK(tb::testing::ReadBytes(out / "report.md") == "second\n");
  CHECK(Names(parent) == std::set<std::string>{"report"});
}

TEST_CASE("StagedDirectory left unpublished, or refused, leaves the old output and no temporary",
          "[reporting][output_files]") {
  const fs::path parent = Fresh("staged_fail");
  const fs::path out = parent / "report";
  fs::create_directories(out);
  tb::testing::WriteBytes(out / "report.md", "old\n");
  SECTION("an exception before Publish") {
    try {
      StagedDirectory stage(out.string(), "report.md");
      tb::testing::WriteBytes(stage.path() / "report.md", "half");
      throw std::runtime_error("writing failed");
    } catch (const std::runtime_error&) {
    }
    CHECK(tb::testing::ReadBytes(out / "report.md") == "old\n");
  }
  SECTION("a directory without the marker is not replaced") {
    const fs::path other = parent / "photos";
    fs::create_directories(other);
    tb::testing::WriteBytes(other / "holiday.jpg", "not a report");
    {
      StagedDirectory stage(other.string(), "report.md");
      tb::testing::WriteBytes(stage.path() / "report.md", "new\n");
      CHECK_THROWS_WITH(stage.Publish(), Catch::Contains("holds no report.md"));
    }
    CHECK(tb::testing::ReadBytes(other / "holiday.jpg") == "not a report");
    CHECK(Names(other) == std::set<std::string>{"holiday.jpg"});
  }
  std::set<std::string> left = Names(parent);
  left.erase("photos");
  CHECK(left == std::set<std::string>{"report"});
}

TEST_CASE("StagedDirectory removes the temporaries of a writer that died", "[reporting][output_files]") {
  const fs::path parent = Fresh("stale");
  // pid 2^22 + 1 is above Linux's pid_max limit: certainly no live process.
  const fs::path stale = parent / ".report.tmp-4194305-0";
  fs::create_directories(stale);
  tb::testing::WriteBytes(stale / "report.md", "orphan");
  StagedDirectory stage((parent / "report").string(), "report.md");
  CHECK_FALSE(fs::exists(stale));
}

}  // namespace
}  // namespace tb::testing

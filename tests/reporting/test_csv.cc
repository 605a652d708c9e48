#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "reporting/csv.h"
#include "tests/test_files.h"
#include "tests/test_scratch.h"

namespace tb::testing {
namespace {

namespace fs = std::filesystem;
using namespace tb::reporting;

TEST_CASE("CsvField quotes commas, quotes and line breaks (RFC 4180) and nothing else", "[reporting][csv]") {
  CHECK(CsvField("cup") == "cup");
  CHECK(CsvField("") == "");
  CHECK(CsvField("combined (c_ext >= +0.5)") == "combined (c_ext >= +0.5)");
  CHECK(CsvField("a,b") == "\"a,b\"");
  CHECK(CsvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(CsvField("\"") == "\"\"\"\"");
  CHECK(CsvField("two\nlines") == "\"two\nlines\"");
  CHECK(CsvField("cr\r") == "\"cr\r\"");
  CHECK(CsvField("semi;colon 'single'") == "semi;colon 'single'");
}

TEST_CASE("CsvTable writes the header and rows, each field quoted as needed", "[reporting][csv]") {
  CsvTable t({"scene", "rate"});
  t.AddRow({"box, cup and bottle", "0.500000"}).AddRow({"plate", ""});
  CHECK(t.columns() == 2);
  CHECK(t.rows() == 2);
  CHECK(t.str() == "scene,rate\n\"box, cup and bottle\",0.500000\nplate,\n");
}

TEST_CASE("CsvTable refuses a row of the wrong length", "[reporting][csv]") {
  CsvTable t({"a", "b"});
  CHECK_THROWS_AS(t.AddRow({"1"}), std::logic_error);
  CHECK_THROWS_AS(t.AddRow({"1", "2", "3"}), std::logic_error);
  CHECK(t.rows() == 0);
  CHECK(t.str() == "a,b\n");
}

TEST_CASE("CsvFile is complete on disk after every row, and a bad row leaves it as it was", "[reporting][csv]") {
  const fs::path dir = ScratchRoot() / "csv_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "t.csv").string();
  CsvFile f(path, {"x", "label"});
  CHECK(tb::testing::ReadBytes(path) == "x,label\n");
  f.Row(std::vector<std::string>{"1", "a,b"});
  CHECK(tb::testing::ReadBytes(path) == "x,label\n1,\"a,b\"\n");
  f.Row(std::vector<double>{0.1234567, 1e-7});
  CHECK(tb::testing::ReadBytes(path) == "x,label\n1,\"a,b\"\n0.123457,1e-07\n");
  CHECK_THROWS_WITH(f.Row(std::vector<double>{1.0}), Catch::Contains(path) && Catch::Contains("1 fields"));
  CHECK(tb::testing::ReadBytes(path) == "x,label\n1,\"a,b\"\n0.123457,1e-07\n");
  // Only the file itself: no temporaries beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);
}

TEST_CASE("CsvFile names the path it cannot write", "[reporting][csv]") {
  const fs::path missing = ScratchRoot() / "csv_no_such_dir" / "deeper" / "t.csv";
  fs::remove_all(ScratchRoot() / "csv_no_such_dir");
  CHECK_THROWS_WITH(CsvFile(missing.string(), {"a"}), Catch::Contains(missing.string()));
  CHECK_FALSE(fs::exists(missing.parent_path()));
}

}  // namespace
}  // namespace tb::testing

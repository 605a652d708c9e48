// `testbed run --record DIR` and `testbed replay DIR` as a user runs them (docs/record_replay.md):
//   - a recorded scripted campaign replays with exit 0, one "identical" line per trial;
//   - a recording whose gripper readings were altered replays with exit 2 and says DIFFERS;
//   - a damaged recording (devices.json missing) exits 1 naming the file.
// About 15 s: one 3-trial cup campaign and three replays.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_harness.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("testbed run --record and testbed replay", "[apps][cli][replay]") {
  const fs::path dir = tb::testing::ScratchRoot() / "cli_record_replay";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string yaml = tb::testing::ReadBytes(std::string(TB_SOURCE_DIR) + "/tests/data/cup_small.yaml");
  yaml.replace(yaml.find("layouts: 2"), 10, "layouts: 1");
  yaml.replace(yaml.find("../../models"), 12, std::string(TB_SOURCE_DIR) + "/models");
  tb::testing::WriteBytes(dir / "cup.yaml", yaml);
  const fs::path rec = dir / "rec";

  tb::testing::CliResult r =
      tb::testing::RunTestbed({"run", (dir / "cup.yaml").string(), "--db", (dir / "r.sqlite").string(), "--record",
                               rec.string(), "--no-report", "-q"},
                              dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  for (int k = 0; k < 3; ++k) CHECK(fs::exists(rec / ("trial_00000" + std::to_string(k)) / "streams.jsonl"));

  r = tb::testing::RunTestbed({"replay", rec.string()}, dir);
  INFO(r.out << r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("trial 0: plan not replayable (ground-truth source), execution identical"));
  CHECK_THAT(r.out, Contains("trial 2:"));
  CHECK_THAT(r.err, Contains("0 differ from the recording"));

  // Every gripper reading after the execution marker claims the jaws are shut.
  {
    const fs::path s = rec / "trial_000000" / "streams.jsonl";
    std::ifstream in(s);
    std::string line, text;
    bool executing = false;
    while (std::getline(in, line)) {
      nlohmann::json e = nlohmann::json::parse(line);
      executing |= e["dev"] == "marker";
      if (executing && e["dev"] == "gripper" && e["op"] == "read") e["state"]["width"] = 0.0;
      text += e.dump() + "\n";
    }
    in.close();
    tb::testing::WriteBytes(s, text);
  }
  r = tb::testing::RunTestbed({"replay", rec.string()}, dir);
  INFO(r.out << r.err);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains("trial 0: plan not replayable (ground-truth source), execution DIFFERS"));
  CHECK_THAT(r.err, Contains("1 differ from the recording"));

  fs::remove(rec / "trial_000001" / "devices.json");
  r = tb::testing::RunTestbed({"replay", rec.string()}, dir);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("trial_000001/devices.json"));
}

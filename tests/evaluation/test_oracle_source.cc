// The oracle ablation source (evaluation/oracle_source.h) on one plate layout: it plans from the same
// perception as "ega" with every kept primitive moved onto the true edge, it is an experimenter source
// (the interface hands it ground truth, the ega source it never), and its plan says how far perception
// was off.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "campaign/campaign_spec.h"
#include "campaign/ega_source.h"
#include "campaign/trial_runner.h"
#include "evaluation/oracle_source.h"

namespace {

std::string PlateScenario(const std::string& generator) {
  return "name: oracle_plate\n"
         "scene: " +
         std::string(TB_SOURCE_DIR) +
         "/models/scenes/plate.xml\n"
         "seed: 8\n"
         "layouts: 1\n"
         "randomise:\n"
         "  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}\n"
         "generator:\n"
         "  name: " +
         generator +
         "\n"
         "  params: {modes: gr, max_pairs: 1, all_eight_pairs: 0, grasp_depth: 0.005}\n";
}

}  // namespace

TEST_CASE("the oracle source replaces perceived geometry by the true edges", "[evaluation][oracle][gl]") {
  tb::RegisterOracleGraspSource();
  tb::TrialRunner oracle(tb::ParseScenario(PlateScenario("ega_oracle"), "oracle.yaml", ""));
  CHECK(dynamic_cast<tb::ExperimenterGraspSource*>(&oracle.source()) != nullptr);
  const tb::TrialRecord r = oracle.Run(0);
  REQUIRE(!r.plan_info.empty());
  const nlohmann::json plan = nlohmann::json::parse(r.plan_info);
  REQUIRE(plan.contains("oracle"));
  CHECK(plan["variant"] == "oracle");
  const int replaced = plan["oracle"]["replaced"].get<int>();
  CHECK(replaced > 20);
  CHECK(replaced == plan["primitives"].get<int>());
  // Perception is off by millimetres and degrees, not by nothing and not by decimetres.
  const double shift = plan["oracle"]["position_shift_mm_median"].get<double>();
  CHECK(shift > 0.01);
  CHECK(shift < 30.0);
  // The grasped pair lies on the true plate (radius 100 mm, 22 mm high), to the ray-cast truth's
  // sub-millimetre accuracy plus the rim's thickness.
  const nlohmann::json layout = nlohmann::json::parse(r.layout_json);
  const Eigen::Vector2d centre(layout["plate"][0].get<double>(), layout["plate"][1].get<double>());
  for (const Eigen::Vector3d& X : {r.prim_i_pos, r.prim_j_pos}) {
    CHECK((X.head<2>() - centre).norm() < 0.102);
    CHECK(X.z() > -0.002);
    CHECK(X.z() < 0.025);
  }

  // The robot's own source is not an experimenter source: the runner gives it no ground truth.
  tb::TrialRunner ega(tb::ParseScenario(PlateScenario("ega"), "ega.yaml", ""));
  CHECK(dynamic_cast<tb::ExperimenterGraspSource*>(&ega.source()) == nullptr);
  CHECK(dynamic_cast<tb::RobotGraspSource*>(&ega.source()) != nullptr);
  const tb::TrialRecord e = ega.Run(0);
  CHECK_FALSE(nlohmann::json::parse(e.plan_info).contains("oracle"));
  // Same layout, same perception: the oracle kept at most as many primitives as "ega" perceived.
  CHECK(replaced + plan["oracle"]["dropped"].get<int>() == nlohmann::json::parse(e.plan_info)["primitives"].get<int>());
}

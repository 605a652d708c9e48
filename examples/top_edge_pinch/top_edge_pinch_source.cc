// The "top_edge_pinch" grasp source (docs/developing.md): the robot looks with its own stereo camera,
// drops edges that cannot lie on an object on the table (examples/perception_stage), and pinches the
// highest edges from above (top_edge_pinch.h). A RobotGraspSource: it sees the Robot only, never the
// simulator. It registers itself by name; linking this object file into a program is enough.
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "algorithms/grasping/reflex.h"
#include "campaign/grasp_source.h"
#include "devices/drivers/stereo_rectifier.h"
#include "examples/perception_stage/table_filter.h"
#include "examples/top_edge_pinch/top_edge_pinch.h"

namespace tb::examples {
namespace {

class TopEdgePinchSource : public RobotGraspSource {
 public:
  explicit TopEdgePinchSource(const Scenario& s)
      : params_(TopEdgePinchParams::FromParams(s.generator->params, s.source_path)) {
    table_.table_z = params_.floor_z;
  }
  std::string name() const override { return "top_edge_pinch"; }
  int slots() const override { return params_.pinches; }
  bool needs_camera() const override { return true; }  // the trial runner gives the robot its camera
  std::string LayoutInfo() const override { return info_; }

  std::vector<PlannedGrasp> Plan(Robot& robot) override {
    if (robot.camera == nullptr) throw std::runtime_error("top_edge_pinch: the robot has no stereo camera");
    const Result<StereoFrame> frame = robot.camera->Capture();
    if (!frame.ok()) throw std::runtime_error("top_edge_pinch: capture failed: " + frame.status.ToString());
    const StereoCalibration& calib = robot.camera->calibration();
    if (front_end_ == nullptr) {  // made once, from the camera's own calibration
      front_end_ = std::make_unique<StereoFrontEnd>(calib, StereoFrontEndParams{});
      rectifier_ = StereoRectifier(calib);
    }
    cv::Mat left, right;
    rectifier_.Apply(frame.value.left, frame.value.right, left, right);
    const StereoPerception seen = front_end_->Process(left, right);
    // World frame, inside the arm's workspace, depth-reliable edges only; then the table filter.
    std::optional<Eigen::AlignedBox3d> workspace;
    if (robot.arm != nullptr) workspace = robot.arm->limits().workspace;
    ReflexInput edges = ReflexInputFromStereo(seen, calib, workspace);
    const int dropped = FilterByTableHeight(table_, &edges);
    const std::vector<EdgePinch> pinches = PlanTopEdgePinches(edges.primitives, params_);

    std::vector<PlannedGrasp> out(static_cast<size_t>(slots()));
    for (size_t k = 0; k < out.size(); ++k) {
      PlannedGrasp& g = out[k];
      g.none = k >= pinches.size();  // fewer edges than slots: no trial for the rest
      if (g.none) continue;
      g.name = "top_edge_pinch:" + std::to_string(k);
      g.type = "top_edge_pinch";  // the row of the success tables
      g.target = "*";             // the robot does not know which object it grasps
      g.X_WE = pinches[k].X_WE;
      g.opening = params_.opening;
      g.pinch = true;
      g.max_pinch_width = params_.max_pinch_width;
      g.prim_i = pinches[k].primitive;
      g.prim_i_pos = edges.primitives[static_cast<size_t>(pinches[k].primitive)].X;
    }
    info_ = nlohmann::json{{"generator", "top_edge_pinch"},
                           {"primitives_3d", seen.primitives.size()},
                           {"edges", edges.primitives.size()},
                           {"dropped_by_table_filter", dropped},
                           {"pinches", pinches.size()}}
                .dump();
    return out;
  }

 private:
  TopEdgePinchParams params_;
  TableFilterParams table_;
  std::unique_ptr<StereoFrontEnd> front_end_;
  StereoRectifier rectifier_;
  std::string info_;
};

// Static registration: runs when the program starts, before main().
[[maybe_unused]] const bool kRegistered = [] {
  RegisterGraspSource("top_edge_pinch", [](const Scenario& s) { return std::make_unique<TopEdgePinchSource>(s); });
  return true;
}();

}  // namespace
}  // namespace tb::examples

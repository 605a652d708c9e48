#include "algorithms/objectbirth/object_birth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "devices/motion.h"

namespace tb::objectbirth {

void BirthParams::ValidateOrThrow() const {
  if (frames < 1) throw std::invalid_argument("BirthParams.frames: expected >= 1, got " + std::to_string(frames));
  if (!std::isfinite(step_deg) || std::abs(step_deg) > 45.0)
    throw std::invalid_argument("BirthParams.step_deg: expected a finite step of at most 45 degrees, got " +
                                std::to_string(step_deg));
  if (!axis.allFinite() || axis.norm() < 1e-9)
    throw std::invalid_argument("BirthParams.axis: expected a non-zero finite direction, got a zero-length axis");
  if (!present_position.allFinite())
    throw std::invalid_argument("BirthParams.present_position: expected a finite world point");
  if (!(move_speed > 0.0)) throw std::invalid_argument("BirthParams.move_speed: expected > 0 m/s");
  if (!(settle >= 0.0)) throw std::invalid_argument("BirthParams.settle: expected >= 0 s");
  if (!(hand_reach >= 0.0) || !std::isfinite(hand_reach))
    throw std::invalid_argument("BirthParams.hand_reach: expected a finite value >= 0 m");
  accumulator.ValidateOrThrow();
}

BirthResult RunObjectBirth(Robot& robot, const StereoCalibration& calibration, const StereoFrontEndParams& fe_params,
                           const BirthParams& params, Accumulator* accumulator, Accumulator* baseline,
                           BirthObserver* observer, const std::vector<Accumulator*>& variants) {
  params.ValidateOrThrow();
  if (accumulator == nullptr) throw std::invalid_argument("RunObjectBirth: no accumulator");
  if (robot.camera == nullptr || robot.arm == nullptr || robot.gripper == nullptr || robot.clock == nullptr)
    throw std::invalid_argument("RunObjectBirth: the robot needs a clock, an arm, a gripper and a stereo camera");
  using WallClock = std::chrono::steady_clock;
  BirthResult out;
  Result<GripperState> g = robot.gripper->Read();
  if (!g.ok()) {
    out.error = "gripper: " + g.status.ToString();
    return out;
  }
  if (g.value.width <= params.min_held_width) {
    out.error = "no grasp to start from: the jaws are closed to " + std::to_string(g.value.width) +
                " m (at most BirthParams.min_held_width = " + std::to_string(params.min_held_width) + " m)";
    return out;
  }
  Guard guard;
  guard.max_force = 0.0;  // the held object's weight loads the wrist; only the safety limit applies
  guard.max_touch = 0.0;
  guard.settle_timeout = 2.0;
  Result<EndEffectorState> ee = robot.arm->Read();
  if (!ee.ok()) {
    out.error = "arm: " + ee.status.ToString();
    return out;
  }
  if (params.present) {
    // Up (if the presentation point is higher), across, then down: the held object never sweeps
    // lower than it already is on the way.
    const Eigen::Vector3d p0 = ee.value.setpoint.translation(), p1 = params.present_position;
    const double z = std::max(p0.z(), p1.z());
    for (const Eigen::Vector3d& via : {Eigen::Vector3d(p0.x(), p0.y(), z), Eigen::Vector3d(p1.x(), p1.y(), z), p1}) {
      Pose target = ee.value.setpoint;
      target.translation() = via;
      const MoveResult mv = MoveLinear(robot, target, params.move_speed, guard);
      if (mv.stop != MoveStop::kReached) {
        out.error = std::string("presentation move: ") + ToString(mv.stop) + " " + mv.status.ToString();
        return out;
      }
    }
  }
  const Eigen::Isometry3d X_WC1 = calibration.X_WC1, X_C1W = calibration.X_WC1.inverse();
  StereoFrontEndParams fe = fe_params;
  if (params.hand_reach > 0) {
    // The disparity of the nearest point the held object can have, from the robot's own TCP reading.
    Result<EndEffectorState> at = robot.arm->Read();
    if (!at.ok()) {
      out.error = "arm: " + at.status.ToString();
      return out;
    }
    const RectifiedGeometry rect = RectifiedGeometry::FromCalibration(calibration);
    const Eigen::Vector3d tcp = rect.R1 * (X_C1W * at.value.X_WE).translation();  // rectified left frame
    const double fB = -rect.P2(0, 3), z = tcp.z() - params.hand_reach;
    if (fB > 0 && z > 0) fe.matching.max_disparity = std::max(fe.matching.max_disparity, fB / z);
  }
  out.max_disparity = fe.matching.max_disparity;
  StereoFrontEnd front_end(calibration, fe);
  const Eigen::Vector3d axis = params.axis.normalized();
  const Eigen::Matrix3d step = Eigen::AngleAxisd(params.step_deg * M_PI / 180.0, axis).toRotationMatrix();
  Pose X_prev = Pose::Identity(), X_first = Pose::Identity();
  for (int f = 0; f <= params.frames; ++f) {
    if (f > 0) {
      Result<EndEffectorState> now = robot.arm->Read();
      if (!now.ok()) {
        out.error = "arm: " + now.status.ToString();
        return out;
      }
      Pose target = now.value.setpoint;
      target.linear() = step * target.linear();
      const MoveResult mv = MoveLinear(robot, target, params.move_speed, guard);
      if (mv.stop != MoveStop::kReached) {
        out.error = "rotation " + std::to_string(f) + ": " + ToString(mv.stop) + " " + mv.status.ToString();
        return out;
      }
    }
    if (params.settle > 0) {
      if (Status w = Wait(robot, params.settle); !w.ok()) {
        out.error = "settle: " + w.ToString();
        return out;
      }
    }
    Result<EndEffectorState> st = robot.arm->Read();
    Result<GripperState> gs = robot.gripper->Read();
    Result<StereoFrame> frame = robot.camera->Capture();
    if (!st.ok() || !gs.ok() || !frame.ok()) {
      out.error = "frame " + std::to_string(f) + ": " +
                  (!st.ok()   ? st.status.ToString()
                   : !gs.ok() ? gs.status.ToString()
                              : frame.status.ToString());
      return out;
    }
    const Pose X_WE = st.value.X_WE;
    if (f == 0) X_first = X_WE;
    // The object moves with the TCP: its world motion since the last frame, seen from C1.
    const Eigen::Isometry3d motion_C =
        f == 0 ? Eigen::Isometry3d::Identity() : Eigen::Isometry3d(X_C1W * X_WE * X_prev.inverse() * X_WC1);
    const Eigen::Isometry3d X_C1E = X_C1W * X_WE;
    const auto t0 = WallClock::now();
    // No optic flow: the confirmation test uses position and orientation only.
    StereoPerception perception = front_end.Process(frame.value.left, frame.value.right);
    const auto t1 = WallClock::now();
    FrameUpdate u = accumulator->Update(perception, motion_C, X_C1E, gs.value.width);
    if (baseline != nullptr) baseline->Update(perception, motion_C, X_C1E, gs.value.width);
    for (Accumulator* v : variants) v->Update(perception, motion_C, X_C1E, gs.value.width);
    const auto t2 = WallClock::now();
    out.front_end_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    out.accumulate_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    out.updates.push_back(u);
    out.frames = f;
    if (observer != nullptr) observer->OnFrame(f, frame.value, perception, *accumulator, u);
    X_prev = X_WE;
  }
  out.turned_deg = Eigen::AngleAxisd(X_prev.linear() * X_first.linear().transpose()).angle() * 180.0 / M_PI;
  out.ok = true;
  return out;
}

}  // namespace tb::objectbirth

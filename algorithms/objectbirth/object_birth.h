// "Birth of an object" (docs/objectbirth.md): the robot, holding an object it grasped, presents it to
// its stereo camera and turns it step by step; the accumulator (accumulator.h) keeps the 3D primitives
// that move as the robot's own TCP motion predicts. Device layer only: the camera, the arm's measured
// TCP and the gripper's width; the camera's pose X_WC1 is the given calibration's (the model's or
// one the robot estimated itself, hand_eye.h), never ground truth.
// Sequence: check that the jaws hold something → move to the presentation pose (position given,
// orientation kept) → frame 0 → `frames` times: rotate by `step_deg` about `axis` (world frame,
// through the TCP), settle, capture, perceive, accumulate with motion = measured TCP(t)·TCP(t−1)⁻¹
// brought into C1 by the calibration.
#pragma once

#include <string>
#include <vector>

#include "algorithms/objectbirth/accumulator.h"
#include "algorithms/perception/stereo_front_end.h"
#include "devices/robot.h"

namespace tb::objectbirth {

struct BirthParams {
  int frames = 32;                                     // rotation steps; frames 0..frames are captured
  double step_deg = 5.0;                               // rotation per frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();     // world frame, through the TCP; normalised on use
  bool present = true;                                 // move to present_position first
  Eigen::Vector3d present_position{0.0, -0.32, 0.36};  // world [m]: ≈ 0.38 m in front of the rig
  double move_speed = 0.10;                            // m/s for the presentation move
  double settle = 0.3;                                 // s of stillness before each capture (the object swings)
  double min_held_width = 0.004;                       // m: jaws closed to this or less hold nothing
  // The held object lies within this of the TCP [m]: after the presentation move the stereo matcher's
  // disparity range is widened (never narrowed) to reach depth z_TCP − hand_reach, so that the object's
  // near side can be matched at all (at the presentation point, 0.38 m away, the default 200 px of
  // StereoMatchParams::max_disparity end at 0.35 m). 0: the front end's range as given.
  double hand_reach = 0.15;
  AccumulatorParams accumulator;
  // Throws std::invalid_argument naming "BirthParams.<field>" (a zero-length axis among them).
  void ValidateOrThrow() const;
};

class BirthObserver {
 public:
  virtual ~BirthObserver() = default;
  // After frame `frame` was accumulated (the referee may take ground-truth snapshots now).
  virtual void OnFrame(int frame, const StereoFrame& images, const StereoPerception& perception,
                       const Accumulator& accumulator, const FrameUpdate& update) = 0;
};

struct BirthResult {
  bool ok = false;
  std::string error;  // why it stopped early (a device refusal, nothing held)
  int frames = 0;     // rotation steps done (frames accumulated − 1)
  std::vector<FrameUpdate> updates;
  double front_end_ms = 0;   // sum over frames, wall time of StereoFrontEnd::Process
  double accumulate_ms = 0;  // sum over frames, wall time of Accumulator::Update (both accumulators)
  double turned_deg = 0;     // measured rotation of the TCP between the first and last frame
  double max_disparity = 0;  // [px] the stereo matcher's upper disparity bound used (hand_reach)
};

// Runs the whole sequence. `calibration` is the rig's calibration with the X_WC1 the robot believes;
// `baseline`, if given, is fed the same frames with its own parameters (e.g. no pruning) for comparison,
// and so is every accumulator of `variants` (an evaluation's parameter study on the same frames).
BirthResult RunObjectBirth(Robot& robot, const StereoCalibration& calibration, const StereoFrontEndParams& front_end,
                           const BirthParams& params, Accumulator* accumulator, Accumulator* baseline = nullptr,
                           BirthObserver* observer = nullptr, const std::vector<Accumulator*>& variants = {});

}  // namespace tb::objectbirth

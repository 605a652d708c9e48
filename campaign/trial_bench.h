// The bench a trial runs on: the robot (devices only, what the algorithms see) plus what the
// experimenter does and sees around a trial (reset the world, lay the objects out, watch where they
// are, read the physics' counters). The trial runner drives a campaign through this interface only,
// so the same runner works on an in-process simulator (campaign/sim_bench.h) and on a simulator in
// another process behind the loopback robot protocol (campaign/remote_bench.h, docs/robot_server.md).
//
// Contract
//  - robot() has no camera set; the runner sets robot().camera (the bench's camera or a
//    recalibrated view of it) when a grasp source or a phase needs one.
//  - Reset() puts the world back to its initial state and cycles the devices through
//    deactivate/activate (as after a re-home); ApplyLayout(seed) then lays the scene out
//    (sim/layout_randomiser.h) and re-syncs the devices; Settle(n) steps the physics n steps.
//  - A failing call returns a Status naming what failed; nothing throws for a physics failure.
//  - truth() is for scoring and for experimenter grasp sources only, never for a robot source.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign_spec.h"
#include "devices/robot.h"
#include "devices/status.h"
#include "devices/stereo_camera.h"

namespace tb {

class SimStereoCamera;
class SimWorld;

// The referee's eyes: poses of the scene's movable objects and of the TCP, from ground truth.
class WorldTruth {
 public:
  virtual ~WorldTruth() = default;
  virtual std::vector<std::string> Objects() const = 0;
  virtual bool HasObject(const std::string& body) const = 0;
  virtual Pose BodyPose(const std::string& body) const = 0;
  virtual Pose TcpPose() const = 0;
};

// The physics' counters, read at a trial's start and end.
struct PhysicsCounters {
  int64_t steps = 0;          // mj_step calls since the world was made
  double step_seconds = 0.0;  // wall time spent inside them
  double time = 0.0;          // simulated time (reset by a divergence)
  double timestep = 0.0;
  bool diverged = false;
  std::string divergence;  // the simulator's warning when diverged
  bool over_budget = false;
  bool interrupted = false;
};

class TrialBench {
 public:
  virtual ~TrialBench() = default;
  virtual Robot& robot() = 0;
  virtual const WorldTruth& truth() const = 0;

  virtual Status Reset() = 0;
  virtual Status ApplyLayout(uint64_t layout_seed) = 0;
  virtual Status Settle(int steps) = 0;
  // Refuse to step more than `steps` further steps (-1: no budget), until the next call.
  virtual void SetStepBudget(int64_t steps) = 0;
  virtual PhysicsCounters counters() const = 0;
  // A stop request: checked before every step (or every request, remotely); see TrialRunner.
  virtual void set_interrupt(const std::atomic<bool>* flag) = 0;

  // The stereo camera of the scenario's camera block, made on first use; throws naming the problem
  // (bad camera names, image size). Its lifecycle is the caller's (configure, activate).
  virtual StereoCamera* camera() = 0;
  // The camera exists (camera() was called).
  virtual bool has_camera() const = 0;
  // Image realism: the noise and exposure of the next frames follow from (seed, first_frame)
  // (sim/render/sim_stereo_camera.h); no effect when the scenario's realism is off.
  virtual void ReseedCamera(uint64_t seed, uint64_t first_frame) = 0;

  // The simulator itself, for experimenter sources and phases that score against it; nullptr where
  // the simulator is not in this process.
  virtual SimStereoCamera* truth_camera() { return nullptr; }
  virtual const SimWorld* world() const { return nullptr; }
  // Where this bench is, for messages: "in-process" or the robot's address.
  virtual std::string where() const = 0;
  // Why the bench can run no more trials (a lost robot link), "" while it can.
  virtual std::string broken() const { return ""; }
};

}  // namespace tb

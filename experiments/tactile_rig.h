// The laboratory around the simulated robot for the tactile experiments: the world, the arm, the gripper
// and the FSR fingertips wired into a tb::Robot (as SimRig does, but with the sensor configuration an
// experiment asks for), the experimenter's hands on the scene (fixtures, friction, payload masses) and
// the reference instruments (a scale = the normal force on a fixture, from MuJoCo).
// The robot side of every experiment uses only the Robot (device layer); HostTip is what the host PC
// makes of the counts (algorithms/haptics), with the nominal calibration it believes in.
//
// Bench pose (models/scenes/tactile_bench.xml): TCP approach +x_W, closing +z_W, so the LEFT pad faces
// down (−z_W) with its tip frame x_T (north) = +x_W, y_T (east) = −y_W. Units: m, N, rad, s.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "algorithms/haptics/quadrant_readout.h"
#include "algorithms/haptics/tip_response.h"
#include "devices/motion.h"
#include "experiments/experiment_spec.h"
#include "sim/sim_devices.h"
#include "sim/sim_tactile_fingertips.h"
#include "sim/world.h"

namespace tb::experiments {

// The sensor options an experiment's SensorSpec describes (preset + overrides), for both tips.
SimTactileOptions MakeTactileOptions(const SensorSpec& sensor);

class TactileRig {
 public:
  // Throws MujocoError / std::runtime_error naming the scene or the device that failed to configure.
  TactileRig(const std::string& scene_path, const SimTactileOptions& tactile);

  Robot& robot() { return robot_; }
  SimWorld& world() { return *world_; }
  SimTactileFingertips& tips() { return *tips_; }
  SimGripper& gripper() { return *gripper_; }

  // --- the experimenter's hands (ground-truth access, never the robot's) ---
  // Moves a mocap fixture; R = its orientation (columns: its x, y, z axes in world).
  void PlaceFixture(const std::string& body, const Eigen::Vector3d& p, const Eigen::Matrix3d& R);
  // Sliding friction of every explicit contact pair involving `geom`; mu = 0 makes them frictionless
  // (condim 1). Throws naming the geom if no pair involves it.
  void SetPairFriction(const std::string& geom, double mu);
  // Mass of a body (kg), with its inertia scaled alike. Throws naming the body if unknown or massless.
  void SetBodyMass(const std::string& body, double mass_kg);
  // Free body `body` to pose (p, R) at rest.
  void PlaceFreeBody(const std::string& body, const Eigen::Vector3d& p, const Eigen::Matrix3d& R);
  // Summed contact normal force (N) between geom `geom` and any geom of body `body` (the scale reading).
  double NormalForce(const std::string& geom, const std::string& body) const;
  Pose BodyPose(const std::string& body) const;

  // --- robot motions used by several experiments (device layer only) ---
  // The bench pose with the left pad face at height pad_z above (x, y) and the jaws at `opening`.
  // Moves there with a free (unguarded) motion. Fails with the motion's status.
  Status GoToBench(const Eigen::Vector3d& pad_point, double speed = 0.15);
  Pose BenchPose(const Eigen::Vector3d& pad_point) const;

 private:
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<SimClock> clock_;
  std::unique_ptr<SimEndEffector> arm_;
  std::unique_ptr<SimGripper> gripper_;
  std::unique_ptr<SimTactileFingertips> tips_;
  Robot robot_;
};

// The host's view of one tip: counts → conductance → quadrant forces, force estimate, Ŝ and P.
struct HostReading {
  haptics::Quad conductance_s{};                // S
  haptics::Quad force_n{};                      // per quadrant, N (0 for a silent quadrant)
  double force_estimate_n = 0.0;                // eq. 5 on the sum of conductances (0 when nothing conducts)
  haptics::Quad share{};                        // Ŝ = f / Σf (L1), zeros when Σf = 0
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // P = (n − s, e − w)/Σf
  bool valid = false;                           // the reading was valid and something conducted
};
struct HostTip {
  haptics::ReadoutConfig readout;  // the host's belief about the electronics (defaults = the sim's)
  haptics::SumCalibration cal;     // eq. 4/5 (the paper's unit)
  HostReading Read(const QuadrantReading& r) const;
};

// Touch protocol of [F] §4.3: from the current setpoint move along `direction` at `speed`; stop as soon as
// tip `tip`'s calibrated force estimate exceeds `stop_force_n` (the motion goes on for `stop_latency_s`
// more, the reaction time of the sensor → PC → robot loop), hold for `hold_s`, take the last sample.
// No contact within `max_travel`: contact = false. Device faults and the wrist safety limit end it.
struct TouchResult {
  Status status;
  bool contact = false;
  double travel = 0.0;           // m along direction when the stop triggered
  double stop_estimate_n = 0.0;  // host force estimate at the stop
  QuadrantReading reading;       // the measurement: last sample of the hold
  HostReading host;              // its host interpretation
  double hold_mean_force_n = 0;  // mean host force estimate over the hold samples
};
TouchResult GuardedTouch(Robot& robot, const HostTip& host, int tip, const Eigen::Vector3d& direction, double speed,
                         double max_travel, double stop_force_n, double hold_s, double stop_latency_s = 0.0);

// Straight setpoint motion at `speed` without guards, ignoring whether the compliant arm reaches it.
Status MoveSetpoint(Robot& robot, const Pose& target, double speed);

}  // namespace tb::experiments

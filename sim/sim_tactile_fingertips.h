// Simulated four-quadrant FSR fingertips (MicroJoystick / MicroNav 360 style): a FingertipSensor driver
// that feeds the MuJoCo contacts on each pad geom into one tactile::TipSensorModel per pad and reports the
// model's raw ADC counts (TipInfo::unit "counts", TipInfo::sample_rate = the model's sampling rate, 10 Hz
// for the presets). The sensor physics and every parameter are in sim/tactile/README.md.
//
// Per physics step (a SimWorld controller, so the sensor sees every step even if nobody reads it):
//   for each contact involving pad k with a constraint row: F_W = force on the pad (mj_contactForce,
//   rotated to world, sign flipped when the pad is geom1), point and force expressed in the pad's tip-frame
//   site T (z out of the pad, x north, y east), PadContact = ContactFromForceOnPad(p_T, R_TW·F_W);
//   then model_k.Update(t, contacts). Torsional/rolling friction torques (condim 6) are not sensed, nor
//   contacts that do not press on the pad face (compression ≤ 0: the pad box's edge or side touched from
//   the side, on the real sensor its housing).
// Read() returns each model's newest sample at or before the world time (zero-order hold); `outer` is the
// summed normal force (N) on each finger link geom, as in SimFingertips.
//
// Geometry from the model (SimTactileOptions::geometry_from_model): the support radius r of the quadrants
// is the distance from the pad site to its "<pad>_n" cell site if the MJCF has one (8 mm on the shipped
// gripper), and max_contact_offset_m is raised to the pad geom's half-diagonal + 2 mm so a contact
// anywhere on the pad face is plausible.
//
// Bad input: an out-of-range sensor configuration throws std::runtime_error from the constructor, naming
// the tip and the field (e.g. "SimTactileFingertips left tip: fsr.adc_bits = 0: expected ..."). NaN or
// implausible contact data (non-finite numbers, a contact off the pad, a force above
// mechanics.max_force_n) make the model's samples of that interval invalid
// (QuadrantReading::valid = false, all quadrants 0); FingertipSensor::Read() then reports kFault.
//
// Time: the world may be reset (time going back); the models then restart unloaded at the new time.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "devices/fingertip_sensor.h"
#include "sim/gripper_names.h"
#include "sim/tactile/tip_sensor_model.h"
#include "sim/world.h"

namespace tb {

struct SimTactileOptions {
  // One model configuration per pad: index 0 = left, 1 = right (the order of tips()).
  std::array<tactile::TactileModelConfig, 2> tip;
  bool geometry_from_model = true;  // support radius and contact-offset limit from the MJCF (see above)
};

// Both tips from one preset ("microjoystick" or "micronav", case-insensitive), with different noise and
// part seeds per tip (left noise/part seed = seed, right = seed + 1). Throws std::runtime_error
// "<where>: unknown tactile preset ..." for another name.
SimTactileOptions MakeSimTactileOptions(const std::string& preset, std::uint64_t seed = 1,
                                        const std::string& where = "fingertips");

class SimTactileFingertips : public FingertipSensor {
 public:
  // Throws std::runtime_error naming the tip and field if a configuration is out of range.
  SimTactileFingertips(SimWorld* world, SimTactileOptions options, GripperNames names = {});
  ~SimTactileFingertips() override;
  std::vector<TipInfo> tips() const override;

  // Diagnostics and ground truth, for tests, benches and experiment scoring (not for algorithms).
  // The model of tip k (0 left, 1 right) as configured (after geometry_from_model).
  const tactile::TipSensorModel& model(int tip) const;
  // The contacts fed to tip k at the last update, in its tip frame.
  const std::vector<tactile::PadContact>& last_contacts(int tip) const;
  // Number of per-step updates since activation.
  std::int64_t update_count() const { return update_count_; }

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnDeactivate() override;
  Result<TactileFrame> DoRead() override;

 private:
  // Collects the pad contacts of the current mjData and updates both models at the world time.
  void UpdateModels();

  SimWorld* world_;
  SimTactileOptions options_;
  GripperNames names_;
  std::array<int, 2> pad_geom_{-1, -1}, pad_site_{-1, -1}, finger_geom_{-1, -1};
  std::array<std::unique_ptr<tactile::TipSensorModel>, 2> models_;
  std::array<std::vector<tactile::PadContact>, 2> contacts_;
  std::array<double, 2> outer_{0.0, 0.0};
  int controller_id_ = -1;
  std::int64_t update_count_ = 0;
};

}  // namespace tb

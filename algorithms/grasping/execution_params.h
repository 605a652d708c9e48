// The executor's settings (algorithms/grasping/grasp_execution.h): a plain struct, apart from the
// executor so that a campaign scenario (campaign/campaign_spec.h) can hold one as its `execution`.
#pragma once

namespace tb {

class TouchReadout;  // devices/fingertip_sensor.h

// A campaign scenario sets every member but `readout` (campaign/campaign_spec.h: `execution:`, and
// `verdict:` for empty_width, max_pinch_width and drop_width_delta).
struct ExecutionParams {
  double pregrasp_distance = 0.10;  // m, stand-off along -approach before the guarded approach
  // Transfer to the pre-grasp through a safe plane: up to this world height first (orientation
  // kept), across above the pre-grasp (turning to the grasp orientation), then straight down to it.
  // The robot knows nothing of the scene, but everything it may grasp stands on the table below
  // this plane; a straight transfer from the park pose sweeps through the objects. <= 0: direct.
  double transfer_height = 0.30;    // m, world z
  double transfer_speed = 0.15;     // m/s, free moves to the pre-grasp
  double approach_speed = 0.05;     // m/s, guarded approach
  double approach_max_force = 4.0;  // N, guard on wrist contact force during the approach
  double approach_max_touch = 0.3;  // N, guard on fingertip/side touch during the approach
  double grip_force = 20.0;         // N per jaw
  double close_speed = 0.05;        // m/s
  double lift_height = 0.15;        // m
  double lift_speed = 0.10;         // m/s
  double hold_time = 2.0;           // s
  bool shake = false;               // shake after the hold: +-shake_amplitude along y, shake_cycles times
  double shake_amplitude = 0.03;    // m
  int shake_cycles = 2;
  double shake_speed = 0.2;         // m/s
  double empty_width = 0.004;       // m: closed to this or less = nothing held
  double max_pinch_width = 0.0;     // m: pinch stopping wider = too wide (0: no check)
  double drop_width_delta = 0.004;  // m: width shrinking more than this after closing = lost
  double hold_touch = 0.2;          // N: each tip must read at least this while holding (if tactile);
                                    // for an opening grasp each finger's outer side instead
  double side_touch = 0.2;          // N: outer-side touch that counts as contact (R_fc of side_contact plans)
  // Raw tip readings → newtons for every touch threshold above (devices/fingertip_sensor.h); null:
  // the tips report newtons. Not owned.
  const TouchReadout* readout = nullptr;
};

}  // namespace tb

// Example grasp planner (docs/developing.md): pinch the highest 3D edges from straight above.
//
// Input: world-frame edge primitives, as the robot perceived them (GraspPrimitive: position X,
// direction t). Rule, per pinch k = 0 .. pinches-1:
//   candidates: edges whose direction is within max_tilt_deg of horizontal (a pinch from above closes
//     across the edge, which needs a horizontal edge) and at least min_separation away (horizontally)
//     from every edge already pinched;
//   pick: the highest candidate (largest X.z; ties: the lower index);
//   TCP: approach a = −z (down), closing line c = z × t_h (horizontal, across the edge; t_h = t with
//     z removed, normalised), fingertips at max(X.z − grasp_depth, floor_z + floor_clearance), so the
//     TCP is at (X.x, X.y, that + tip_offset) (the fingertips are tip_offset beyond the TCP).
// Fewer pinches than asked when the candidates run out. Pure geometry: no devices, no simulator.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "algorithms/grasping/ega.h"
#include "devices/types.h"

namespace tb::examples {

struct TopEdgePinchParams {
  int pinches = 1;                                // grasp slots per layout
  double grasp_depth = 0.008;                     // fingertips pass the edge by this, downwards [m]
  double tip_offset = 0.015;                      // fingertips beyond the TCP (models/gripper) [m]
  double opening = 0.04;                          // initial jaw width [m]
  double max_pinch_width = 0.02;                  // a pinch stopping wider is "too wide" [m]
  double max_tilt_deg = 30.0;                     // edge at most this far from horizontal
  double min_separation = 0.03;                   // between pinched edges, horizontally [m]
  double floor_z = 0.0, floor_clearance = 0.003;  // the table the robot works on [m]
  // From a scenario's generator.params (keys as the member names); throws std::runtime_error
  // "<where>: generator.params.<key>: expected ..., got ..." on unknown keys and bad values.
  static TopEdgePinchParams FromParams(const std::map<std::string, std::string>& params, const std::string& where);
};

struct EdgePinch {
  int primitive = -1;            // index into the input
  Pose X_WE = Pose::Identity();  // TCP at grasp time
};

std::vector<EdgePinch> PlanTopEdgePinches(const std::vector<GraspPrimitive>& edges, const TopEdgePinchParams& params);

}  // namespace tb::examples

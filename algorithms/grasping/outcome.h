// Outcome classes of a grasp trial as the robot itself judges them (finger width, touch, force).
// ToString/ParseOutcome are implemented in campaign/outcome_names.cc.
#pragma once

#include <string>

namespace tb {

// The robot's own verdict, from finger width and touch only. The paper's classes (docs/grasping.md, "Signals"):
// kEarlyContact = R_fe, kClosedEmpty = R_fl, kTooWide = R_ft, kOpenedNoContact = R_fh,
// kNoSideContact = R_fc, kSuccess = R_g.
enum class Outcome {
  kSuccess,          // holding something after lift and hold
  kEarlyContact,     // contact (wrist force or touch) before reaching the grasp pose
  kClosedEmpty,      // jaws closed to (near) zero: nothing between them
  kTooWide,          // stopped wider than a pinch allows
  kOpenedNoContact,  // opening grasp reached full width with no contact
  kNoSideContact,    // opening grasp without contact on the finger sides
  kLost,             // had it after closing, lost it during lift/hold/shake (width collapsed)
  kUnreachable,      // the pose violates the workspace or could not be reached
  kSimError,         // the simulation diverged (NaN / MuJoCo warning); no verdict
  kHardwareFault,    // a device faulted (stalled stream, NaN reading, lost line); no verdict
};
const char* ToString(Outcome outcome);
// Parses ToString's output; returns false on an unknown name.
bool ParseOutcome(const std::string& text, Outcome* outcome);
inline bool IsRobotSuccess(Outcome o) { return o == Outcome::kSuccess; }
// False for trials that ended without a verdict (a simulation error or a hardware fault): reports
// count them apart and leave them out of every success rate.
inline bool HasVerdict(Outcome o) { return o != Outcome::kSimError && o != Outcome::kHardwareFault; }

}  // namespace tb

// Fingertip tactile sensors: four quadrant readings (N, S, E, W) per tip, with a timestamp.
// Tip frame T (per pad): z = inward pad normal (towards the other jaw), x = "north", pointing along
// the approach direction (towards the fingertip end), y = z × x = "east".
// Readings are in the sensor's native unit (TipInfo::unit). A reading that failed a plausibility check
// (NaN, out of range) is marked invalid; the device then also reports kFault from Read().
#pragma once

#include <array>
#include <string>
#include <vector>

#include "devices/lifecycle.h"
#include "devices/types.h"

namespace tb {

enum class Quadrant { kNorth = 0, kSouth = 1, kEast = 2, kWest = 3 };

struct QuadrantReading {
  std::array<double, 4> q{0.0, 0.0, 0.0, 0.0};  // indexed by Quadrant
  bool valid = true;
  double sum() const { return q[0] + q[1] + q[2] + q[3]; }
};

struct TactileFrame {
  Timestamp stamp = 0.0;
  std::vector<QuadrantReading> tips;  // indexed like FingertipSensor::tips()
  // Touch on the outer (back) faces of the fingers, N. Used to detect side contacts.
  std::vector<double> outer;
};

struct TipInfo {
  std::string name;            // e.g. "left", "right"
  std::string unit = "N";      // "N" for force-calibrated output, "counts" for raw ADC
  double sample_rate = 500.0;  // Hz
};

// How a host turns one tip's raw reading into the contact force in newtons. Tips that report "N"
// need none (the quadrant sum is the force); raw-count tips (FSRs) need their calibrated inverse,
// which algorithms/haptics provides (haptics::FsrTouchReadout). Guards and verdicts compare newtons.
class TouchReadout {
 public:
  virtual ~TouchReadout() = default;
  virtual double TipNewtons(const QuadrantReading& raw, int tip) const = 0;
};

// The force on tip `tip` of a frame in newtons: raw.sum() without a readout, else the readout's.
inline double TipNewtons(const QuadrantReading& raw, int tip, const TouchReadout* readout) {
  return readout != nullptr ? readout->TipNewtons(raw, tip) : raw.sum();
}

class FingertipSensor : public Component {
 public:
  using Component::Component;
  Result<TactileFrame> Read();
  virtual std::vector<TipInfo> tips() const = 0;

 protected:
  virtual Result<TactileFrame> DoRead() = 0;
};

}  // namespace tb

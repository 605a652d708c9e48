#include "devices/fingertip_sensor.h"

#include <cmath>

namespace tb {

Result<TactileFrame> FingertipSensor::Read() {
  if (Status s = RequireActive("tactile read"); !s.ok()) return {s, {}};
  Result<TactileFrame> r = DoRead();
  if (!r.ok()) return r;
  for (QuadrantReading& tip : r.value.tips) {
    for (double v : tip.q) {
      if (!std::isfinite(v)) tip.valid = false;
    }
    // A reading the driver marked implausible is a device fault, never a number to act on.
    if (!tip.valid) return {Fault("fingertip reading invalid (non-finite or implausible)"), r.value};
  }
  return r;
}

}  // namespace tb

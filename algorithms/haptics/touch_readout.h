// The FSR fingertip's raw counts as newtons, for guards and verdicts (devices/fingertip_sensor.h
// TouchReadout): counts → divider voltage → conductance per quadrant (quadrant_readout.h), summed,
// through the per-sensor sum calibration F = (ΣC − c0)/c1 (the paper's sum-of-conductances law).
// A tip with no conducting quadrant reads 0 N (below every FSR's break force: "no touch"), never the
// calibration's small offset. The host's beliefs: the electronics and each tip's calibration.
#pragma once

#include <vector>

#include "algorithms/haptics/quadrant_readout.h"
#include "devices/fingertip_sensor.h"

namespace tb::haptics {

class FsrTouchReadout : public TouchReadout {
 public:
  // calibrations[k]: tip k's sum calibration (one for every tip; the paper's nominal law by default).
  // Throws std::runtime_error naming the field on a bad readout config or an empty list.
  explicit FsrTouchReadout(ReadoutConfig config = {}, std::vector<SumCalibration> calibrations = {SumCalibration{}});
  double TipNewtons(const QuadrantReading& raw, int tip) const override;

 private:
  ReadoutConfig config_;
  std::vector<SumCalibration> cal_;
};

}  // namespace tb::haptics

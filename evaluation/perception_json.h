// The machine-readable output of `perceive`: one JSON document per stereo pair. Schema "tb.perception/1",
// documented field by field in evaluation/README.md. Units: pixels, radians, metres, milliseconds;
// colours RGB in [0, 1]; 3D quantities both in the left camera optical frame C1 and in the world (X_WC1).
#pragma once

#include <nlohmann/json.hpp>

#include "algorithms/perception/stereo_front_end.h"

namespace tb {

inline constexpr const char* kPerceptionSchema = "tb.perception/1";

nlohmann::json ToJson(const Primitive2D& p);
nlohmann::json ToJson(const StereoHypothesis& h, int index);
// The primitive in C1 and in the world.
nlohmann::json ToJson(const Primitive3D& p_c1, const Primitive3D& p_world);
// Image size, intrinsics of the rectified left view, baseline, P1, P2, R1, X_WC1.
nlohmann::json CalibrationSummary(const StereoCalibration& calibration);
nlohmann::json ParamsSummary(const StereoFrontEndParams& params);

struct PerceptionJsonOptions {
  bool all_hypotheses = false;  // also list every candidate hypothesis (large: ~5 per left primitive)
};

// The whole document. `input` describes where the pair came from, `extra_timing_ms` adds timings of
// stages outside the front end (capture, rendering); both are copied as given.
nlohmann::json PerceptionToJson(const StereoPerception& perception, const StereoCalibration& calibration,
                                const StereoFrontEndParams& params, const nlohmann::json& input,
                                const nlohmann::json& extra_timing_ms, const PerceptionJsonOptions& options = {});

}  // namespace tb

#include "devices/stereo_camera.h"

namespace tb {

Result<StereoFrame> StereoCamera::Capture() {
  if (Status s = RequireActive("stereo capture"); !s.ok()) return {s, {}};
  Result<StereoFrame> r = DoCapture();
  if (r.ok() && (r.value.left.empty() || r.value.right.empty() || r.value.left.size() != r.value.right.size())) {
    return {{StatusCode::kFault, name() + ": empty or mismatched stereo images"}, {}};
  }
  return r;
}

}  // namespace tb

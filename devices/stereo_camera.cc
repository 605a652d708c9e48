#include "devices/stereo_camera.h"

namespace tb {

Result<StereoFrame> StereoCamera::capture() {
  if (Status s = require_active("stereo capture"); !s.ok()) return {s, {}};
  Result<StereoFrame> r = do_capture();
  if (r.ok() && (r.value.left.empty() || r.value.right.empty() || r.value.left.size() != r.value.right.size())) {
    return {{StatusCode::kFault, name() + ": empty or mismatched stereo images"}, {}};
  }
  return r;
}

}  // namespace tb

#include "devices/types.h"

#include <algorithm>
#include <cmath>

namespace tb {

bool MakeToolPose(const Vec3& position, const Vec3& approach, const Vec3& closing, Pose* X_WE) {
  const double na = approach.norm();
  if (!(na > 1e-9) || !position.allFinite() || !closing.allFinite()) return false;
  const Vec3 z = approach / na;
  const Vec3 c = closing - closing.dot(z) * z;  // drop the component along the approach
  const double nc = c.norm();
  if (!(nc > 1e-6 * std::max(1.0, closing.norm())) || nc < 1e-9) return false;
  const Vec3 y = c / nc;
  const Vec3 x = y.cross(z);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  X_WE->setIdentity();
  X_WE->linear() = R;
  X_WE->translation() = position;
  return true;
}

double AngleBetween(const Quat& a, const Quat& b) {
  const double d = std::abs(a.normalized().dot(b.normalized()));
  if (std::isnan(d)) return d;  // std::min would hide a NaN as "no rotation"
  return 2.0 * std::acos(std::min(1.0, d));
}

}  // namespace tb

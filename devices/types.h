// Plain data types of the device layer. Units: metres, radians, seconds, newtons.
// Frames (monogram notation): X_WE = pose of the end-effector (tool centre point) frame E in world W.
// The TCP frame E: z = approach direction (out of the palm, towards the object), y = finger closing
// line (the left finger sits at +y), x = y × z, the normal of the plane in which the fingers move.
#pragma once

#include <Eigen/Geometry>

namespace tb {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Pose = Eigen::Isometry3d;

// Device time in seconds since the device was activated (simulation time in sim).
using Timestamp = double;

struct Wrench {
  Vec3 force = Vec3::Zero();   // N, world frame, acting on the tool from the environment
  Vec3 torque = Vec3::Zero();  // N·m, world frame, about the TCP
};

// Builds the TCP pose from a position, an approach direction and a closing direction.
// approach and closing need not be unit or exactly orthogonal: closing is orthogonalised against
// approach. Returns false (pose untouched) if either is near zero or they are near parallel.
bool MakeToolPose(const Vec3& position, const Vec3& approach, const Vec3& closing, Pose* X_WE);

// Rotation angle (rad, in [0, pi]) between two orientations.
double AngleBetween(const Quat& a, const Quat& b);

}  // namespace tb

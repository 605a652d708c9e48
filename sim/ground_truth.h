// Ground truth from the simulator, for SCORING ONLY. Nothing in algorithms/ may see this; it is the
// referee's view: object poses, contacts with the gripper, whether an object is lifted.
#pragma once

#include <string>
#include <vector>

#include "devices/types.h"
#include "sim/gripper_names.h"
#include "sim/world.h"

namespace tb {

class GroundTruth {
 public:
  explicit GroundTruth(const SimWorld* world, const GripperNames& names = {});

  // Bodies with a free joint, except the gripper mount: the movable objects of the scene.
  std::vector<std::string> Objects() const;
  bool HasObject(const std::string& body) const;
  // World pose of a body's frame. Throws MujocoError naming the model if unknown.
  Pose BodyPose(const std::string& body) const;
  // TCP pose (the gripper mount frame).
  Pose TcpPose() const;
  // Number of active contacts between the body's geoms and the gripper's geoms, and their total
  // normal force (N).
  int GripperContacts(const std::string& body, double* normal_force = nullptr) const;
  // Contacts between the body and anything that is neither the gripper nor the body itself.
  int EnvironmentContacts(const std::string& body) const;

 private:
  bool IsGripperBody(int body) const;
  const SimWorld* world_;
  int gripper_root_ = -1;
};

}  // namespace tb

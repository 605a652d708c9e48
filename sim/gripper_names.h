// Names the simulated devices look up in a scene's MJCF. The defaults match models/gripper/gripper.xml;
// a user's own gripper model only has to provide these elements (or override the names).
#pragma once

#include <string>

namespace tb {

struct GripperNames {
  std::string target_mocap = "gripper_target";  // mocap body: the TCP setpoint
  std::string mount = "gripper_mount";          // body whose frame is the TCP
  std::string palm = "gripper_palm";            // child of the mount, carries the F/T site
  std::string ft_force = "gripper_ft_force";    // force sensor at the flange
  std::string ft_torque = "gripper_ft_torque";  // torque sensor at the flange
  std::string width_tendon = "gripper_width";   // tendon length = opening between the pads
  std::string jaw_actuator = "gripper_jaws";    // motor on the tendon, force per jaw
  std::string pad_left = "gripper_pad_left";    // pad geom AND its tip-frame site
  std::string pad_right = "gripper_pad_right";
  std::string finger_left = "gripper_finger_left_col";  // finger link geoms (side/outer contact)
  std::string finger_right = "gripper_finger_right_col";
  std::string finger_left_body = "gripper_finger_left";
  std::string finger_right_body = "gripper_finger_right";
};

}  // namespace tb

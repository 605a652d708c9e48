// The set of devices an algorithm may use. Non-owning; whoever builds the drivers owns them.
// Algorithms receive a Robot and nothing else from the world.
#pragma once

#include "devices/clock.h"
#include "devices/end_effector.h"
#include "devices/fingertip_sensor.h"
#include "devices/gripper.h"
#include "devices/stereo_camera.h"

namespace tb {

struct Robot {
  Clock* clock = nullptr;
  EndEffector* arm = nullptr;
  Gripper* gripper = nullptr;
  FingertipSensor* tactile = nullptr;  // may be null: no tactile sensing
  StereoCamera* camera = nullptr;      // may be null: no vision
};

}  // namespace tb

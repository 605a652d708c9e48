# The abstract device layer: contracts, safety limits and the motion routines built on them.
# No MuJoCo here, ever: drivers for the simulator live in sim/, hardware/replay drivers in devices/drivers/.
tb_hot_code()
tb_add_library(tb_devices
  SOURCES status.cc lifecycle.cc types.cc safety_limits.cc gripper.cc end_effector.cc
          fingertip_sensor.cc stereo_camera.cc motion.cc
  DEPS Eigen3::Eigen opencv_core
  EXPORT)

add_subdirectory(drivers)

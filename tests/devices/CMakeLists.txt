tb_add_test(test_devices
  SOURCES test_lifecycle.cc test_safety_limits.cc test_motion.cc
  DEPS tb_devices
  LABELS devices)

add_subdirectory(drivers)

tb_add_test(test_devices
  SOURCES test_lifecycle.cc test_safety_limits.cc test_motion.cc
  DEPS tb_devices
  LABELS devices)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/drivers/CMakeLists.txt)
  add_subdirectory(drivers)
endif()

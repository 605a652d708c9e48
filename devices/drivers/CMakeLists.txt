# Drivers that implement the device layer without a simulator: replay from files, calibration.
# Never links MuJoCo (checked at configure time).
tb_add_library(tb_drivers
  SOURCES stereo_calibration_io.cc file_stereo_camera.cc stereo_calibrate.cc image_file.cc
          stream_json.cc recording.cc replay.cc serial_port.cc tactile_board_protocol.cc tactile_board.cc
          robot_link.cc remote_robot.cc
          video_stereo_camera.cc stereo_rectifier.cc
  DEPS tb_devices Threads::Threads nlohmann_json::nlohmann_json yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_videoio
  EXPORT)

# The Modbus RTU gripper (Debian libmodbus-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus)
target_sources(tb_drivers PRIVATE robotiq_gripper.cc)
target_link_libraries(tb_drivers PUBLIC PkgConfig::LIBMODBUS)

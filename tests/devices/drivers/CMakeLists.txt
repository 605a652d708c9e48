tb_add_test(test_drivers
  SOURCES test_stereo_calibrate.cc test_stereo_rectifier.cc
  DEPS tb_drivers
  LABELS drivers)
# The serial tactile board against a pty emulator playing the FSR model (about 10 s).
tb_add_test(test_tactile_board
  SOURCES test_tactile_board.cc
  DEPS tb_drivers tb_tactile_model
  LABELS drivers)
# The Modbus RTU gripper against a libmodbus server on a pty (about 5 s).
tb_add_test(test_robotiq_gripper
  SOURCES test_robotiq_gripper.cc
  DEPS tb_drivers
  LABELS drivers)
# The VideoCapture stereo camera on FFV1 files written from rendered frames (needs GL: about 2 s).
tb_add_test(test_video_stereo_camera
  SOURCES test_video_stereo_camera.cc
  DEPS tb_drivers tb_render tb_sim
  LABELS drivers)
# The loopback robot protocol and its client drivers against a scripted fake robot on 127.0.0.1
# (under a second).
tb_add_test(test_robot_link
  SOURCES test_robot_link.cc
  DEPS tb_drivers
  LABELS drivers)

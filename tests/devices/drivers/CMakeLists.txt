tb_add_test(test_drivers
  SOURCES test_stereo_calibrate.cc
  DEPS tb_drivers
  LABELS drivers)

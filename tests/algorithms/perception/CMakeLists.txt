tb_add_test(test_perception
  SOURCES test_local_signal.cc test_primitive2d.cc test_stereo.cc test_grouping.cc test_front_end.cc test_multi_hypothesis.cc test_stereo_refine.cc
  DEPS tb_perception opencv_imgproc
  LABELS perception)

# Early vision front end: multi-modal 2D primitives, stereo matching, 3D primitives, grouping.
# Pure algorithms: OpenCV, Eigen, tb_relations and the device-layer calibration header (no MuJoCo, no sim/).
tb_add_library(tb_perception
  SOURCES local_signal.cc primitive2d.cc primitive_distance.cc stereo_matching.cc primitive3d.cc
          grouping.cc stereo_front_end.cc
  DEPS tb_relations tb_devices Eigen3::Eigen opencv_core opencv_imgproc opencv_video
  EXPORT)

tb_add_test(test_surfaces
  SOURCES test_voting.cc
  DEPS tb_surfaces tb_surfaces_front_end opencv_imgproc
  LABELS surfaces)
tb_add_test(test_surface_verification
  SOURCES test_haptic_verification.cc
  DEPS tb_surface_verification
  LABELS surfaces)

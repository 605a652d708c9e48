tb_add_test(test_surfaces
  SOURCES test_voting.cc
  DEPS tb_surfaces opencv_imgproc
  LABELS surfaces)

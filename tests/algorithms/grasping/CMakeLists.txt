# EGA hypotheses: plane from a pair, the five EGAs, filter modes and relations (pure geometry).
tb_add_test(test_grasping
  SOURCES test_ega.cc test_ega_filters.cc
  DEPS tb_grasping
  LABELS grasping)

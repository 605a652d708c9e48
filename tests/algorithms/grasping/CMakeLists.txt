# EGA hypotheses: plane from a pair, the five EGAs, filter modes and relations (pure geometry);
# the executor's verdicts of opening grasps (R_fc, R_fh) on mock devices; 3D grouping and the reflex
# pipeline (no GL, no MuJoCo).
tb_add_test(test_grasping
  SOURCES test_ega.cc test_ega_filters.cc test_grasp_verdicts.cc test_grasp_groups.cc test_reflex.cc
          test_safe_stop.cc
  DEPS tb_grasping
  LABELS grasping)

# Evaluation tests (label "evaluation"). Cases that render carry the Catch tag [gl]; ctest runs each case
# in its own process (one GL back-end per process).
tb_add_test(test_evaluation
  SOURCES test_edge_truth.cc test_surface_truth.cc test_roc.cc test_perceive.cc test_perception_report.cc
          test_real_pair.cc test_oracle_source.cc test_birth.cc test_birth_coverage.cc test_perception_realism.cc
  DEPS tb_evaluation opencv_imgcodecs
  LABELS evaluation)
tb_add_test(test_verify
  SOURCES test_verify.cc test_surface_scoring.cc
  DEPS tb_evaluation tb_sim
  LABELS evaluation surfaces)

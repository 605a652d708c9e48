# Shortened runs of the tactile experiments, each asserting the headline shape of the paper's result.
tb_add_test(test_tactile_experiments
  SOURCES test_experiment_spec.cc test_surface_experiments.cc test_cup_experiments.cc test_tactile_crossval.cc
  DEPS tb_experiments
  LABELS experiments tactile)

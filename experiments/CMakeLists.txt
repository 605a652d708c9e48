# The tactile report's experiments run in simulation (scenarios/tactile/*.yaml → CSV, PNG, Markdown).
# Links the simulator (it builds the bench) and the host-side haptics; nothing in algorithms/ links this.
tb_add_library(tb_experiments
  SOURCES experiment_spec.cc experiment_common.cc experiment_report.cc paper_data.cc tactile_rig.cc
          experiment_run.cc linearisation.cc surface_touch.cc cup_experiments.cc
  DEPS tb_reporting tb_sim tb_haptics tb_devices yaml-cpp Eigen3::Eigen)

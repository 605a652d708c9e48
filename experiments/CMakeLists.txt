# The tactile report's experiments run in simulation (scenarios/tactile/*.yaml → CSV, PNG, Markdown).
# Links the simulator (it builds the bench) and the host-side haptics; nothing in algorithms/ links this.
tb_add_library(tb_experiments
  SOURCES experiment_spec.cc experiment_common.cc report_io.cc paper_data.cc tactile_rig.cc
          tactile_experiments.cc linearisation.cc surface_touch.cc cup_experiments.cc
  DEPS tb_sim tb_haptics tb_devices yaml-cpp Eigen3::Eigen)

# Cost of the FSR fingertip driver per physics step, as % of mj_step (target < 5 %). Measures; asserts nothing.
add_executable(bench_tactile_driver bench_tactile_driver.cc)
target_link_libraries(bench_tactile_driver PRIVATE tb_experiments tb_warnings)
target_compile_definitions(bench_tactile_driver PRIVATE TB_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")

# Runs one scenario file: `run_tactile_experiment FILE OUT_DIR` (the same as `testbed experiment FILE --out DIR`).
add_executable(run_tactile_experiment run_tactile_experiment.cc)
target_link_libraries(run_tactile_experiment PRIVATE tb_experiments tb_warnings)

# Fingertip tactile sensor model: contact forces → quadrant ADC counts. MuJoCo-free (Eigen only), so the
# model can be tested and benchmarked without a simulator; sim devices feed it MuJoCo contacts.
tb_add_library(tb_tactile_model
  SOURCES tactile_config.cc pad_mechanics.cc fsr_chain.cc tip_sensor_model.cc
  DEPS Eigen3::Eigen)

# Micro-benchmark: ns per TipSensorModel::Update (compare with mj_step). Measures; asserts nothing.
add_executable(bench_tactile bench_tactile.cc)
target_link_libraries(bench_tactile PRIVATE tb_tactile_model tb_warnings)

# Fingertip tactile sensor model: contact forces → quadrant ADC counts. MuJoCo-free (Eigen only), so the
# model can be tested and benchmarked without a simulator; sim devices feed it MuJoCo contacts.
tb_add_library(tb_tactile_model
  SOURCES tactile_config.cc pad_mechanics.cc fsr_chain.cc tip_sensor_model.cc
  DEPS Eigen3::Eigen)

# Tests of the MuJoCo-free fingertip model (sim/tactile).
tb_add_test(test_tactile_model
  SOURCES test_tactile_config.cc test_fsr_chain.cc test_pad_mechanics.cc test_tip_sensor_model.cc
  DEPS tb_tactile_model
  LABELS tactile)

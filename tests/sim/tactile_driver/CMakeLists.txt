# The FSR fingertip driver on MuJoCo (sim/sim_tactile_fingertips.h) against closed forms and MuJoCo's own
# contact forces, and its bad-input paths.
tb_add_test(test_sim_tactile_driver
  SOURCES test_sim_tactile_fingertips.cc
  DEPS tb_sim tb_haptics
  LABELS sim tactile)

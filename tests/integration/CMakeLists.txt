# Algorithms exercised on the simulated robot (the tests may link the simulator; the algorithms do not).
tb_add_test(test_integration
  SOURCES test_grasp_execution.cc
  DEPS tb_grasping tb_sim
  LABELS integration)

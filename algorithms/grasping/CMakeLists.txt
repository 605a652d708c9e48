# Grasp planning and execution. Device layer only: never links MuJoCo.
tb_add_library(tb_grasping
  SOURCES grasp_execution.cc
  DEPS tb_devices)

# The simulator side: MuJoCo world, simulated devices, ground truth. The only code that links MuJoCo.
tb_hot_code()
tb_add_library(tb_sim_core
  SOURCES mujoco_errors.cc
  DEPS mujoco::mujoco)

tb_add_library(tb_sim
  SOURCES world.cc sim_devices.cc ground_truth.cc sim_rig.cc sim_tactile_fingertips.cc layout_randomiser.cc
  DEPS tb_sim_core tb_devices tb_tactile_model mujoco::mujoco)
add_subdirectory(tactile)
add_subdirectory(render)

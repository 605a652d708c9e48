# Loads and steps every MJCF scene under models/scenes/, checks object masses, the cup's geometry and
# the stereo cameras against the figures in models/README.md and models/common/README.md.
tb_add_test(test_models_scenes
  SOURCES test_scenes.cc
  DEPS tb_sim_core mujoco::mujoco
  LABELS models)

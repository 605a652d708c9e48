# Shortened runs of the tactile experiments, each asserting the headline shape of the paper's result.
# The experiments library lives in experiments/ (added by the top-level CMakeLists.txt); if this tree's top
# level does not add it yet, add it here so the tests can still be built.
if(NOT TARGET tb_experiments AND EXISTS ${PROJECT_SOURCE_DIR}/experiments/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/experiments ${CMAKE_BINARY_DIR}/experiments)
endif()
if(NOT TARGET tb_experiments)
  message(WARNING "tests/experiments: tb_experiments missing; tactile experiment tests are not built")
  return()
endif()
tb_add_test(test_tactile_experiments
  SOURCES test_experiment_spec.cc test_surface_experiments.cc test_cup_experiments.cc test_tactile_crossval.cc
  DEPS tb_experiments
  LABELS experiments tactile)

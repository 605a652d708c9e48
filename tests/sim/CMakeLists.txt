tb_add_test(test_sim
  SOURCES test_world.cc test_sim_devices.cc
  DEPS tb_sim
  LABELS sim)

foreach(sub tactile render tactile_driver)
  add_subdirectory(${sub})
endforeach()

tb_add_test(test_sim
  SOURCES test_world.cc test_sim_devices.cc
  DEPS tb_sim
  LABELS sim)

foreach(sub tactile render tactile_driver)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

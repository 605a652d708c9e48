# Command-line entry points: thin wrappers over campaign/ and sim/. build/bin/testbed.
add_executable(testbed testbed.cc bench.cc)
target_include_directories(testbed PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed PRIVATE tb_campaign tb_drivers tb_evaluation tb_experiments tb_warnings CLI11::CLI11)

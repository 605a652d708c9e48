# Command-line entry points: thin wrappers over campaign/ and sim/. build/bin/testbed.
add_executable(testbed testbed.cc bench.cc)
target_include_directories(testbed PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed PRIVATE tb_campaign tb_drivers tb_evaluation tb_experiments tb_warnings CLI11::CLI11)

# cmake --install puts it in bin/ and its GL plug-ins in lib/ (sim/render/; it looks in <bin>/../lib/):
# a convenience, not part of the graspbed package. Scene names still resolve in this tree's models/scenes/.
install(TARGETS testbed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

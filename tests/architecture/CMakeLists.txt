add_test(NAME architecture.no_simulator_in_algorithms
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.no_simulator_in_algorithms PROPERTIES LABELS architecture)

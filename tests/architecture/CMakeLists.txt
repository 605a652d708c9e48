add_test(NAME architecture.no_simulator_in_algorithms
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.no_simulator_in_algorithms PROPERTIES LABELS architecture)

# The repository stands alone: no file cites the research notes outside it (their folder, their section
# numbers) or a machine path; code and docs cite docs/ pages and the papers by letter and section.
add_test(NAME architecture.self_contained_citations
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.self_contained_citations PROPERTIES LABELS architecture)

# One test-file naming pattern (test_<what>.cc), so a newcomer finds a source's tests by name.
add_test(NAME architecture.test_file_names
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.test_file_names PROPERTIES LABELS architecture)

# One code style, the one .clang-format states (clang-format 14): a change that is not formatted fails.
add_test(NAME architecture.clang_format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.clang_format PROPERTIES LABELS architecture)

# One shape for the commands' stacks: <stack>_spec.h, <stack>_run.h, <stack>_report.h, each stating its stage.
add_test(NAME architecture.stack_shape
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_stacks.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.stack_shape PROPERTIES LABELS architecture)

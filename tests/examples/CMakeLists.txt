# The worked examples of docs/developing.md (label `examples`): their unit tests, and the example
# scenario run through the real `testbed` binary (about 30 s), so the guide cannot rot.
tb_add_test(test_example_top_edge_pinch SOURCES test_top_edge_pinch.cc DEPS tb_example_top_edge_pinch LABELS examples)
tb_add_test(test_example_table_filter SOURCES test_table_filter.cc DEPS tb_example_perception_stage LABELS examples)
tb_add_test(test_example_top_edge_pinch_run SOURCES test_top_edge_pinch_run.cc DEPS tb_campaign_data LABELS examples)
target_compile_definitions(test_example_top_edge_pinch_run PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_example_top_edge_pinch_run testbed)

# scripts/slurm/submit.sh against a real single-node slurm-wlm cluster started by the test itself
# (skipped, exit 77, without slurm-wlm or root). Label slurm; about a minute.
add_test(NAME slurm_submit_shards_merge_report
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:testbed> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test_scratch)
set_tests_properties(slurm_submit_shards_merge_report PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

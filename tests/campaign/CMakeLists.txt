tb_add_test(test_campaign_spec SOURCES test_campaign_spec.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_results_store SOURCES test_results_store.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_wilson SOURCES test_wilson.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_campaign_report SOURCES test_campaign_report.cc DEPS tb_campaign_data LABELS campaign)
# Paper [A] Table I / II builders and their files, on hand-built trials.
tb_add_test(test_paper_tables SOURCES test_paper_tables.cc DEPS tb_campaign_data LABELS campaign)
# The campaign runner end to end (simulates small campaigns from tests/data/; a few seconds).
tb_add_test(test_campaign_run SOURCES test_campaign_run.cc DEPS tb_campaign LABELS campaign)
# The "ega" grasp source end to end: the robot's simulated stereo camera, perception, EGAs, execution
# (GL contexts and small plate campaigns; about 10 s).
tb_add_test(test_ega_campaign SOURCES test_ega_campaign.cc DEPS tb_campaign LABELS campaign)
# Record and replay: recorded campaigns replay bit for bit; tampering is caught (about 40 s).
tb_add_test(test_record_replay SOURCES test_record_replay.cc DEPS tb_campaign tb_drivers LABELS campaign)
# Paper [A] Table II reproduced (docs/grasping.md "Grouping"): the grouped hypothesis counts of the
# four paper scenes, counted by the real pipeline from the robot's camera, lie within 2x of the
# paper's in at least 12 of its 16 cells -- on the calibration layouts, and on 8 layouts of other
# seeds that nothing was calibrated on. Counting only (one grasp per layout): about 10 s.
find_program(TB_BASH bash REQUIRED)
foreach(check "calibration;4;0" "other_layouts;8;2000")
  list(GET check 0 what)
  list(GET check 1 layouts)
  list(GET check 2 offset)
  add_test(NAME campaign.table2_reproduction.${what}
           COMMAND ${TB_BASH} ${PROJECT_SOURCE_DIR}/scripts/sweep_grouping.sh defaults)
  set_tests_properties(campaign.table2_reproduction.${what} PROPERTIES LABELS paper
    ENVIRONMENT "TB_BUILD_DIR=${CMAKE_BINARY_DIR};TB_SWEEP_MIN_WITHIN=12;TB_SWEEP_LAYOUTS=${layouts};TB_SWEEP_SEED_OFFSET=${offset}")
endforeach()
# The loopback robot: campaigns over serve-robot on a thread give the in-process trials; a lost robot
# stops the campaign and a new one resumes it (about 15 s).
tb_add_test(test_robot_server SOURCES test_robot_server.cc DEPS tb_campaign LABELS campaign)

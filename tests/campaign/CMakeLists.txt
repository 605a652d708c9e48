tb_add_test(test_scenario_yaml SOURCES scenario_yaml_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_results_store SOURCES results_store_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_wilson SOURCES wilson_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_report SOURCES report_test.cc DEPS tb_campaign_data LABELS campaign)
# Paper [A] Table I / II builders and their files, on hand-built trials.
tb_add_test(test_paper_tables SOURCES paper_tables_test.cc DEPS tb_campaign_data LABELS campaign)
# The campaign runner end to end (simulates small campaigns from tests/data/; a few seconds).
tb_add_test(test_campaign_runner SOURCES test_campaign_runner.cc DEPS tb_campaign LABELS campaign)
# The "ega" grasp source end to end: the robot's simulated stereo camera, perception, EGAs, execution
# (GL contexts and small plate campaigns; about 10 s).
tb_add_test(test_ega_campaign SOURCES test_ega_campaign.cc DEPS tb_campaign LABELS campaign)
# Record and replay: recorded campaigns replay bit for bit; tampering is caught (about 40 s).
tb_add_test(test_record_replay SOURCES test_record_replay.cc DEPS tb_campaign tb_drivers LABELS campaign)

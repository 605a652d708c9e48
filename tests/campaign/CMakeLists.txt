tb_add_test(test_scenario_yaml SOURCES scenario_yaml_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_results_store SOURCES results_store_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_wilson SOURCES wilson_test.cc DEPS tb_campaign_data LABELS campaign)
tb_add_test(test_report SOURCES report_test.cc DEPS tb_campaign_data LABELS campaign)

# Campaign data: scenario files, the SQLite results store, reports. No simulator dependency, so the
# reporting side builds and tests without MuJoCo.
tb_add_library(tb_campaign_data
  SOURCES campaign_spec.cc results_store.cc campaign_report.cc paper_tables.cc wilson.cc outcome_names.cc merge.cc
  DEPS tb_reporting yaml-cpp PkgConfig::SQLITE3 nlohmann_json::nlohmann_json Eigen3::Eigen)

# The campaign runner: trials on simulated rigs, layouts, grasp sources.
# The "ega" source (ega_source.cc) perceives through the simulated stereo camera the trial runner
# gives the robot (tb_render) and the stereo front end (tb_perception).
tb_add_library(tb_campaign
  SOURCES grasp_source.cc ega_source.cc sim_bench.cc remote_bench.cc robot_server.cc trial_runner.cc trial_recording.cc campaign_run.cc
          trial_budget.cc
  DEPS tb_campaign_data tb_sim tb_drivers tb_render tb_perception tb_grasping tb_haptics tb_objectbirth tb_version Threads::Threads
       opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

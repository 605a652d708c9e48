# Evaluation of the stereo front end: `perceive` (one pair → JSON + overlays), the perception report
# (scores against rendered ground truth over randomised layouts, ROC curves, benchmark).
# Not a layer the robot uses: it links the simulator (for rendering and ground truth) and the front end.
tb_add_library(tb_evaluation
  SOURCES scene_capture.cc edge_truth.cc surface_truth.cc roc.cc overlays.cc perception_json.cc
          png_output.cc scoring.cc perceive.cc perception_spec.cc perception_run.cc perception_report.cc perception_realism.cc vision_benchmark.cc
          real_pair_report.cc real_pair_scales.cc oracle_source.cc surface_scoring.cc verify_spec.cc verify_run.cc
          verify_report.cc birth_spec.cc birth_coverage.cc birth_run.cc birth_report.cc
  DEPS tb_reporting tb_perception tb_surfaces tb_surfaces_front_end tb_surface_verification tb_objectbirth tb_render tb_drivers tb_campaign tb_version nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_videoio)
target_compile_definitions(tb_evaluation PRIVATE TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmarks: executables that measure and assert nothing (timings belong here, not in tests). Each
# prints its figures as ratios against a reference measured in the same run. Built with the project
# unless -DTB_BUILD_BENCHMARKS=OFF; binaries in build/bin/.
#   bench_ega             hypothesis generation time against the number of primitives (docs/grasping.md)
#   bench_perception      the stereo front end against cv::StereoBM / StereoSGBM, one core
#   bench_surfaces        monos + voting against the edge front end, one thread (docs/haptics_surfaces.md)
#   bench_tactile         ns per TipSensorModel::Update against mj_step
#   bench_tactile_driver  the FSR fingertip driver per physics step, as % of mj_step
#   bench_render          ms per stereo pair for each render configuration against bare mjr_render
#   bench_robot_link      trials/s and control-loop latency over the loopback robot against in-process
# The campaign runner's benchmark is `testbed bench` (apps/bench.cc); the scale-out one is
# scripts/slurm/bench.sh.
add_executable(bench_ega bench_ega.cc)
target_link_libraries(bench_ega PRIVATE tb_grasping tb_warnings)

add_executable(bench_perception bench_perception.cc)
target_link_libraries(bench_perception PRIVATE tb_perception tb_evaluation opencv_calib3d opencv_imgcodecs tb_warnings)
target_compile_definitions(bench_perception PRIVATE TB_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")

add_executable(bench_surfaces bench_surfaces.cc)
target_link_libraries(bench_surfaces PRIVATE tb_evaluation tb_warnings)

add_executable(bench_tactile bench_tactile.cc)
target_link_libraries(bench_tactile PRIVATE tb_tactile_model tb_warnings)

add_executable(bench_tactile_driver bench_tactile_driver.cc)
target_link_libraries(bench_tactile_driver PRIVATE tb_experiments tb_warnings)
target_compile_definitions(bench_tactile_driver PRIVATE TB_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")

add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE tb_render tb_warnings)
target_compile_definitions(bench_render PRIVATE TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# (The GL plug-ins it loads are built before tb_render: sim/render/CMakeLists.txt.)

add_executable(bench_robot_link bench_robot_link.cc)
target_link_libraries(bench_robot_link PRIVATE tb_campaign tb_warnings)
target_compile_definitions(bench_robot_link PRIVATE TB_SOURCE_DIR_BENCH="${PROJECT_SOURCE_DIR}")

# Fuzz targets for the three readers of untrusted files (docs/hardening.md). Each target's source is
# plain C++ (LLVMFuzzerTestOneInput) and is linked twice:
#   fuzz_replay_<name>  every build: replays fuzz/corpus/<name> and fuzz/regressions/<name> (ctest -L fuzz)
#   fuzz_<name>         only with TB_FUZZ=ON (clang): the libFuzzer binary scripts/fuzz.sh runs
set(tb_fuzz_targets
  "scenario|tb_campaign_data"
  "calibration|tb_drivers"
  "results_store|tb_campaign_data")

add_library(tb_fuzz_support STATIC fuzz_target.cc)
target_include_directories(tb_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_fuzz_support PRIVATE tb_warnings)

foreach(entry ${tb_fuzz_targets})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 lib)
  set(variants fuzz_replay_${name})
  if(TB_FUZZ)
    list(APPEND variants fuzz_${name})
  endif()
  foreach(exe ${variants})
    add_executable(${exe} fuzz_${name}.cc)
    target_link_libraries(${exe} PRIVATE ${lib} tb_fuzz_support tb_warnings)
    target_compile_definitions(${exe} PRIVATE TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  target_sources(fuzz_replay_${name} PRIVATE replay_main.cc)
  if(TB_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# Every build replays the checked-in fuzz corpus and every crash the fuzzers ever found (fuzz/,
# docs/hardening.md) through the same entry points, so a fixed crash stays fixed without clang.
foreach(name scenario calibration results_store)
  if(TARGET fuzz_replay_${name})
    set(inputs ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
    if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/regressions/${name})
      list(APPEND inputs ${PROJECT_SOURCE_DIR}/fuzz/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${inputs})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()

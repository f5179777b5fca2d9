# Fuzz targets (docs/reliability.md). With -DGRAINLAB_FUZZ=ON (clang, run_fuzz.sh) they are
# libFuzzer binaries; otherwise each is a plain program that replays its seed folder, run
# as an ordinary test so the seeds and every committed crash reproducer run in CI.
foreach(t document checkpoint)
  if(GRAINLAB_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    add_test(NAME fuzz_${t}_seeds COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${t})
    set_tests_properties(fuzz_${t}_seeds PROPERTIES TIMEOUT 300
      ENVIRONMENT "GRAINLAB_PLUGIN_PATH=${GRAINLAB_PLUGIN_BUILD_DIR}")
    add_dependencies(fuzz_${t} grainlab_all_plugins)
  endif()
  target_link_libraries(fuzz_${t} PRIVATE grainlab_core)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/framework/src/scheduler)
endforeach()

# Tests of the input side: parameters, registry (with deliberately broken plugins), the
# document model (JSON/XML, overrides), validation messages and the generated files.
# Test-only plugins go to ${CMAKE_BINARY_DIR}/test-plugins/<case>/, never into the real
# plugin directory, and are not installed.
set(test_plugin_root ${CMAKE_BINARY_DIR}/test-plugins)
set(config_test_plugins "")
function(config_test_plugin case file)
  cmake_parse_arguments(TP "" "NAME" "DEFINES" ${ARGN})
  set(target config_tp_${case}_${file})
  add_library(${target} MODULE ${CMAKE_CURRENT_SOURCE_DIR}/${TP_NAME})
  target_link_libraries(${target} PRIVATE grainlab_core)
  target_compile_definitions(${target} PRIVATE ${TP_DEFINES})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME libgrainlab_${file}
    CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${test_plugin_root}/${case})
  set(config_test_plugins ${config_test_plugins} ${target} PARENT_SCOPE)
endfunction()

config_test_plugin(good probe NAME probe_plugin.cpp)
config_test_plugin(abi future NAME bad_plugins/abi_mismatch.cpp)
config_test_plugin(noabi no_abi NAME bad_plugins/no_abi.cpp)
config_test_plugin(nofactory no_factory NAME bad_plugins/no_factory.cpp)
config_test_plugin(dup probe_a NAME probe_plugin.cpp)
config_test_plugin(dup probe_b NAME probe_plugin.cpp)
config_test_plugin(badname flat NAME probe_plugin.cpp DEFINES PROBE_NAME="flatname")
config_test_plugin(badcat weird NAME probe_plugin.cpp DEFINES PROBE_NAME="weather/rain")
# A factory (constructor) and a setup that throw: reported with the plugin's name.
config_test_plugin(throwctor probe NAME probe_plugin.cpp DEFINES PROBE_THROW_IN_CONSTRUCTOR)
config_test_plugin(throwsetup probe NAME probe_plugin.cpp DEFINES PROBE_THROW_IN_SETUP)
# Same name as the good probe in another directory: shadowed, not a conflict.
config_test_plugin(shadow probe NAME probe_plugin.cpp)

grainlab_add_test(config_tests
  SOURCES test_params.cpp test_registry.cpp test_documents.cpp test_validation.cpp
          test_generated.cpp test_cli.cpp test_checkpoint_checks.cpp ${PROJECT_SOURCE_DIR}/apps/grainlab/listing.cpp
  TIMEOUT 60)
target_include_directories(config_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/grainlab
  ${PROJECT_SOURCE_DIR}/framework/src/scheduler)  # checkpoint.hpp
target_compile_definitions(config_tests PRIVATE GRAINLAB_CONFIG_TEST_PLUGINS="${test_plugin_root}")
add_dependencies(config_tests ${config_test_plugins} grainlab)

# The undrained experiments are generated from the drained bases: the committed files must
# be what the generator writes now (a changed base or generator without regenerating fails).
find_program(GRAINLAB_PYTHON3 python3)
if(GRAINLAB_PYTHON3)
  add_test(NAME experiments_generated
    COMMAND ${GRAINLAB_PYTHON3} ${PROJECT_SOURCE_DIR}/apps/experiments/make_undrained.py --check)
  set_tests_properties(experiments_generated PROPERTIES TIMEOUT 60)
  # the sweeps of docs/speed-accuracy.md, from the small undrained default the same way
  add_test(NAME sweeps_generated
    COMMAND ${GRAINLAB_PYTHON3} ${PROJECT_SOURCE_DIR}/apps/experiments/make_sweeps.py --check)
  set_tests_properties(sweeps_generated PROPERTIES TIMEOUT 60)
endif()

# The bad-document corpus: every file through the real `grainlab validate` (or `run`), its
# exit code and message checked (bad_documents/manifest.tsv).
if(GRAINLAB_PYTHON3)
  add_test(NAME bad_documents
    COMMAND ${GRAINLAB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bad_documents/run_corpus.py $<TARGET_FILE:grainlab>)
  set_tests_properties(bad_documents PROPERTIES TIMEOUT 900
    ENVIRONMENT "GRAINLAB_PLUGIN_PATH=${GRAINLAB_PLUGIN_BUILD_DIR}")
endif()

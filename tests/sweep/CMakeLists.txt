# grainlab sweep (docs/sweeps.md): the expansion's unit tests, the local pool on a tiny
# undrained scene (run, resume, interruption) and the same sweep through a one-node Slurm.
grainlab_add_test(sweep_expand_tests SOURCES test_expand.cpp TIMEOUT 60)

grainlab_add_test(sweep_local_tests SOURCES test_sweep_local.cpp WHOLE TIMEOUT 240)
target_include_directories(sweep_local_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(sweep_local_tests PRIVATE ${HDF5_C_LIBRARIES})
add_dependencies(sweep_local_tests grainlab)

# Starts Slurm daemons as root: one at a time (RESOURCE_LOCK), skipped (77) where it cannot.
find_program(GRAINLAB_BASH bash)
if(GRAINLAB_BASH)
  add_test(NAME sweep_slurm
    COMMAND ${GRAINLAB_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_slurm.sh
            ${CMAKE_BINARY_DIR}/bin/grainlab ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
  set_tests_properties(sweep_slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm_daemons
    ENVIRONMENT "GRAINLAB_PLUGIN_PATH=${GRAINLAB_PLUGIN_BUILD_DIR}" ENVIRONMENT_MODIFICATION "OMP_NUM_THREADS=set:1")
endif()

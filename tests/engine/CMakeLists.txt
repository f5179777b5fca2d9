grainlab_add_test(engine_tests SOURCES test_engine.cpp test_scheduler.cpp test_input_errors.cpp test_environment.cpp test_particle_fields.cpp test_stability.cpp test_busy_machine.cpp test_thread_governor.cpp test_signals.cpp test_time_series.cpp test_wall_force.cpp test_resume_checks.cpp test_full_disk.cpp test_cell_search.cpp test_pair_detect.cpp test_pair_geometry.cpp test_particle_records.cpp test_particle_steps.cpp test_boundary_choice.cpp test_metrics_handle.cpp engine_fixture.cpp
  LIBRARIES ${HDF5_C_LIBRARIES})
# test_scheduler reads results.h5 with tests/results/h5_read.hpp (plain HDF5 C API)
target_include_directories(engine_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
add_dependencies(engine_tests grainlab)

# The grainlab executable (bin/grainlab in the build tree and the install prefix).
add_executable(grainlab main.cpp listing.cpp advise_command.cpp busy_machine.cpp sweep_command.cpp sweep_files.cpp sweep_runner.cpp
  sweep_summary.cpp results_peek.cpp slurm_submit.cpp)
target_link_libraries(grainlab PRIVATE grainlab_core CLI11::CLI11 ${HDF5_C_LIBRARIES})
target_include_directories(grainlab SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_options(grainlab PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(grainlab PRIVATE GRAINLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(grainlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  # installed: find libgrainlab_core next door, wherever the prefix is
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The real plugins are part of a working grainlab: build them with it.
if(TARGET grainlab_all_plugins)
  add_dependencies(grainlab grainlab_all_plugins)
endif()
install(TARGETS grainlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/apps/plot/grainlab_plot.py
  ${PROJECT_SOURCE_DIR}/apps/plot/grainlab_compare.py ${PROJECT_SOURCE_DIR}/apps/plot/compare_inputs.py
  ${PROJECT_SOURCE_DIR}/apps/plot/compare_metrics.py ${PROJECT_SOURCE_DIR}/apps/plot/compare_report.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/grainlab/plot OPTIONAL)

# results.h5 writer (series, arrays, attributes, metadata, snapshots, XDMF, kill -9
# durability) and the plotting script run on a synthetic file.
grainlab_add_test(test_results
  SOURCES test_hdf5_recorder.cpp test_results_durability.cpp test_xdmf.cpp
  LIBRARIES ${HDF5_C_LIBRARIES} ${GRAINLAB_PUGIXML_LIB}
  TIMEOUT 60)
target_include_directories(test_results SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${GRAINLAB_PUGIXML_INC})

# Writes results.h5 files from closed-form curves through Hdf5Recorder for the plot test.
add_executable(make_synthetic_results make_synthetic_results.cpp)
target_link_libraries(make_synthetic_results PRIVATE grainlab_core)
# ctest runs tests, not builds: building the tests builds the writer the scripts call.
add_dependencies(test_results make_synthetic_results)

set(GRAINLAB_SYSTEM_PYTHON /usr/bin/python3)  # Debian's: has matplotlib, h5py, numpy
if(EXISTS ${GRAINLAB_SYSTEM_PYTHON})
  add_test(NAME results_plot_script
    COMMAND ${GRAINLAB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py
            --plot ${PROJECT_SOURCE_DIR}/apps/plot/grainlab_plot.py
            --writer $<TARGET_FILE:make_synthetic_results>
            --work ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  set_tests_properties(results_plot_script PROPERTIES TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
  # grainlab compare on synthetic results.h5 / sweep folders written by the test itself
  # (h5py), also through the grainlab executable's `compare` subcommand.
  add_test(NAME results_compare_script
    COMMAND ${GRAINLAB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare.py
            --compare ${PROJECT_SOURCE_DIR}/apps/plot/grainlab_compare.py
            --grainlab $<TARGET_FILE:grainlab>
            --work ${CMAKE_CURRENT_BINARY_DIR}/compare_test)
  set_tests_properties(results_compare_script PROPERTIES TIMEOUT 180 ENVIRONMENT "MPLBACKEND=Agg")
else()
  message(STATUS "results_plot_script and results_compare_script tests skipped: ${GRAINLAB_SYSTEM_PYTHON} not found")
endif()

# ParaView's XDMF 3 reader on snapshots.xdmf, when ParaView is installed (optional).
find_program(GRAINLAB_PVPYTHON pvpython)
if(GRAINLAB_PVPYTHON)
  add_test(NAME results_xdmf_paraview
    COMMAND ${GRAINLAB_PVPYTHON} --force-offscreen-rendering
            ${CMAKE_CURRENT_SOURCE_DIR}/test_xdmf_paraview.py
            $<TARGET_FILE:make_synthetic_results> ${CMAKE_CURRENT_BINARY_DIR}/xdmf_paraview)
  set_tests_properties(results_xdmf_paraview PROPERTIES TIMEOUT 120)
  add_test(NAME results_xdmf_paraview_fluid
    COMMAND ${GRAINLAB_PVPYTHON} --force-offscreen-rendering
            ${CMAKE_CURRENT_SOURCE_DIR}/test_xdmf_paraview_fluid.py
            $<TARGET_FILE:make_synthetic_results> ${CMAKE_CURRENT_BINARY_DIR}/xdmf_paraview_fluid)
  set_tests_properties(results_xdmf_paraview_fluid PROPERTIES TIMEOUT 120)
endif()

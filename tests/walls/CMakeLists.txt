# Moving and rotating planes, per-wall contact counts, wall contacts in snapshots.
grainlab_add_test(walls_tests SOURCES test_moving_planes.cpp test_turning_planes.cpp test_wall_outputs.cpp test_metrics_doc.cpp
  ../engine/engine_fixture.cpp
  LIBRARIES ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(walls_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})

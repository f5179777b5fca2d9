# The CFD mesh library (docs/mesh.md): moving mesh and space conservation, solid volume
# fraction and its conservation (against the former quadrature: reference_sphere_box.hpp),
# interpolation and force distribution, thread independence.
# No plugins, fast.
grainlab_add_test(mesh_tests SOURCES test_moving_mesh.cpp test_void_fraction.cpp
  test_interpolation.cpp test_threads.cpp test_sphere_box.cpp test_overlap_reference.cpp
  LIBRARIES grainlab_mesh TIMEOUT 120)

grainlab_add_test(fluid_tests SOURCES test_lumped_undrained.cpp test_uniform_flow.cpp test_coupling.cpp ../engine/engine_fixture.cpp)
# The scene's time scales and the fluid verdicts (docs/time-scales.md); plugins through the Registry.
grainlab_add_test(time_scale_tests SOURCES test_time_scales.cpp ../engine/engine_fixture.cpp LIBRARIES grainlab_fluid_common
  TIMEOUT 120)
# fluid/uniform_flow's cells resolution (docs/fluid-models.md): Ergun per cell through a
# random packing, the pore pressure per wall, the snapshot fields, the coupling interval.
grainlab_add_test(cell_flow_tests SOURCES test_cell_flow.cpp ../engine/engine_fixture.cpp
  LIBRARIES grainlab_mesh ${HDF5_C_LIBRARIES} TIMEOUT 600)
target_include_directories(cell_flow_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
# The particle side the field solvers share (field_coupling.hpp): momentum balance between
# the grains' drag and the fluid's cells, the gradient force, checkpoints, the cell guard.
grainlab_add_test(field_coupling_tests SOURCES test_field_coupling.cpp ../engine/engine_fixture.cpp
  LIBRARIES grainlab_fluid_field OpenMP::OpenMP_CXX)
# grainlab_piso_core (docs/fluid-piso.md): the PISO solver of Eqs. 16-18 on the moving mesh
# against exact answers (acoustic speed, sealed compression, Darcy, Terzaghi), its guards,
# save/load and the cost of a 16^3 step.
grainlab_add_test(piso_core_tests SOURCES test_piso_core.cpp LIBRARIES grainlab_piso_core TIMEOUT 300)
# The field solvers as plugins on particles: sealed limit against the lumped fluid, a
# settling sphere's terminal slip, statistics per coupling, resume, the acoustic guard.
grainlab_add_test(field_solver_tests SOURCES test_field_solvers.cpp ../engine/engine_fixture.cpp
  LIBRARIES ${HDF5_C_LIBRARIES} TIMEOUT 300)
target_include_directories(field_solver_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
# The Darcy pore-pressure core of fluid/cvode_compressible (docs/fluid-darcy.md): Terzaghi,
# the sealed limit, solid-carried fluid, the stiff regime, guards and checkpoints.
grainlab_add_test(darcy_core_tests SOURCES test_darcy_core.cpp LIBRARIES grainlab_darcy_core TIMEOUT 300)
# grainlab advise on the shipped small undrained experiments (the executable, real plugins).
grainlab_add_test(advise_tests SOURCES test_advise.cpp TIMEOUT 120)
add_dependencies(advise_tests grainlab)

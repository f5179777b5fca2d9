# grainlab_fluid_common: the pore fluid's time scales (acoustic, pore pressure diffusion)
# and the two verdicts on a fluid model, a uniform-pressure model too crude or a field
# solver more than the scene needs (docs/time-scales.md), for every fluid plugin, the field
# solvers to come included. Header-only, not a plugin.
add_library(grainlab_fluid_common INTERFACE)
target_include_directories(grainlab_fluid_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grainlab_fluid_common INTERFACE grainlab_drag_common grainlab_cell_test
  grainlab_core)

# grainlab_fluid_field: the particle side of the field solvers' coupling (mesh, exact
# fluid fraction, drag split, loads on the grains, wall pressures; field_coupling.hpp).
# Static and position-independent: linked into each field solver plugin.
add_library(grainlab_fluid_field STATIC src/field_coupling.cpp src/field_fluid.cpp)
set_target_properties(grainlab_fluid_field PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(grainlab_fluid_field PUBLIC grainlab_fluid_common grainlab_mesh PRIVATE OpenMP::OpenMP_CXX)

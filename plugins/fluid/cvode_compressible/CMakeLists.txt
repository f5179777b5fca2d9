# grainlab_darcy_core: the Darcy-limit pore-pressure solver on the moving mesh, integrated by
# CVODE (docs/fluid-darcy.md). A static, position-independent library that the
# fluid/cvode_compressible plugin (the particle coupling) links; not a plugin itself.
add_library(grainlab_darcy_core STATIC darcy_core.cpp darcy_rhs.cpp ilu0.cpp nested_dissection.cpp
  cvode_session.cpp)
set_target_properties(grainlab_darcy_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(grainlab_darcy_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(grainlab_darcy_core PUBLIC grainlab_mesh grainlab_fluid_common grainlab_core
  PRIVATE grainlab_sundials_sparse)

# The plugin: the core on the grains through the field solvers' shared layer.
grainlab_add_plugin(fluid/cvode_compressible SOURCES cvode_compressible.cpp
  LIBRARIES grainlab_darcy_core grainlab_fluid_field)

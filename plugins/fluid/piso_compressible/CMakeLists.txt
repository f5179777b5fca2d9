# grainlab_piso_core: the numerical core of fluid/piso_compressible (docs/fluid-piso.md),
# PISO for the compressible volume-averaged Navier-Stokes equations (Eqs. 16-18) on the
# moving structured mesh (Eq. 19). A static library, not a plugin: the plugin wrapper
# (the particle coupling) links it into its shared object, hence position-independent.
add_library(grainlab_piso_core STATIC piso_core.cpp)
set_target_properties(grainlab_piso_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(grainlab_piso_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(grainlab_piso_core PUBLIC grainlab_mesh grainlab_fluid_common grainlab_core
  Eigen3::Eigen)
target_compile_options(grainlab_piso_core PRIVATE -Wall -Wextra -Wpedantic)

# The plugin: the core on the grains through the field solvers' shared layer.
grainlab_add_plugin(fluid/piso_compressible SOURCES piso_compressible.cpp
  LIBRARIES grainlab_piso_core grainlab_fluid_field)

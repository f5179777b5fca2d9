# grainlab_micromech: the micromechanics math shared by the sink plugins (fabric, force
# anisotropy, stress-force-fabric, Love-Weber stress, orientation bins) and by the macro
# stress sink. A static PIC library, not a plugin: each plugin .so links its own copy.
file(GLOB micromech_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(grainlab_micromech STATIC ${micromech_sources})
set_target_properties(grainlab_micromech PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)
target_include_directories(grainlab_micromech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grainlab_micromech PUBLIC grainlab_core Eigen3::Eigen)
target_compile_options(grainlab_micromech PRIVATE -Wall -Wextra -Wpedantic)

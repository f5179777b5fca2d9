# grainlab_generator_common: what the generators share (the box they fill). Header-only,
# not a plugin: the generator plugins link it for its include directory.
add_library(grainlab_generator_common INTERFACE)
target_include_directories(grainlab_generator_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grainlab_generator_common INTERFACE grainlab_core)

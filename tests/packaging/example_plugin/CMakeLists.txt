cmake_minimum_required(VERSION 3.25)
project(stokes_drag LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(grainlab 0.1 REQUIRED)  # brings grainlab::core and grainlab_add_plugin()

# Builds libgrainlab_drag_stokes.so into this build directory.
grainlab_add_plugin(drag/stokes SOURCES stokes.cpp)

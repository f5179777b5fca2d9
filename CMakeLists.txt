cmake_minimum_required(VERSION 3.25)
project(grainlab VERSION 0.1.0 DESCRIPTION "CFD-DEM virtual laboratory for granular soils" LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No errno from math functions and no floating-point traps: nothing reads either, and
# with them GCC can neither vectorise a loop containing std::sqrt nor compute both sides of
# a select (the contact kernels). Neither changes IEEE rounding: results stay bitwise.
add_compile_options(-fno-math-errno -fno-trapping-math)
# No a * b + c contracted into FMA: the hot loops are compiled for several vector levels
# (grainlab/simd.hpp), the wider ones with FMA available, and must round alike.
add_compile_options(-ffp-contract=off)
# Sanitizer builds (CMakePresets.json "asan-ubsan", .ci/sanitize): every target, the plugins
# included, so that a plugin's fault is caught in the plugin. UBSan findings are errors.
set(GRAINLAB_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address,undefined (empty: none)")
if(GRAINLAB_SANITIZE)
  add_compile_options(-fsanitize=${GRAINLAB_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GRAINLAB_SANITIZE})
endif()
find_program(GRAINLAB_CCACHE ccache)
if(GRAINLAB_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GRAINLAB_CCACHE})
endif()

# The fuzzing build (tests/fuzz/run_fuzz.sh, its own build folder): clang, every library
# instrumented for libFuzzer's coverage and for AddressSanitizer and UBSan (UB aborts), so
# a finding inside the core or a plugin is caught where it happens.
option(GRAINLAB_FUZZ "build tests/fuzz as libFuzzer targets (clang, a separate build folder)" OFF)
if(GRAINLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRAINLAB_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/framework/cmake)
include(GNUInstallDirs)
include(GrainlabDependencies)   # find_package for every dependency, naming Debian packages
include(GrainlabPlugin)         # grainlab_add_plugin()

set(GRAINLAB_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/lib/grainlab/plugins)
set(GRAINLAB_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/grainlab/plugins)

add_subdirectory(framework)
add_subdirectory(plugins)
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

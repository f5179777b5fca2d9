# libgrainlab_core: the physics-free core (registry, experiment graph, scheduler, DEM
# engine data structures, results). Plugins and the grainlab executable link to it.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(grainlab_core SHARED ${core_sources})
add_library(grainlab::core ALIAS grainlab_core)
target_include_directories(grainlab_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(grainlab_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Boost::headers
         Boost::filesystem ${CMAKE_DL_LIBS}
  PRIVATE ${HDF5_C_LIBRARIES} ${GRAINLAB_PUGIXML_LIB})
target_include_directories(grainlab_core SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS}
  ${GRAINLAB_PUGIXML_INC} ${GRAINLAB_VALIJSON_INC})
target_compile_options(grainlab_core PRIVATE -Wall -Wextra -Wpedantic)

# Search paths the registry knows without being told: the build tree's plugin folder, used
# only by a core library that lies inside the build tree (search_paths.cpp).
target_compile_definitions(grainlab_core PRIVATE
  GRAINLAB_BUILD_TREE="${CMAKE_BINARY_DIR}"
  GRAINLAB_BUILD_PLUGIN_DIR="${GRAINLAB_PLUGIN_BUILD_DIR}"
  GRAINLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The git revision a run records (/meta, --version), read at every build, not only at
# configure time: a pull or a commit followed by a rebuild records the new one.
set(GRAINLAB_GIT_REV_FILE ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.inc)
add_custom_target(grainlab_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${GRAINLAB_GIT_REV_FILE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${GRAINLAB_GIT_REV_FILE}
  COMMENT "git revision")
add_dependencies(grainlab_core grainlab_git_revision)
target_include_directories(grainlab_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(grainlab_core PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

install(TARGETS grainlab_core EXPORT grainlabTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/grainlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# libgrainlab_mesh (grainlab::mesh): the CFD mesh and coupling fields, exported with the core.
add_subdirectory(mesh)

# ---- the installed package: find_package(grainlab) for plugins built out of tree -------
include(CMakePackageConfigHelpers)
set_target_properties(grainlab_core PROPERTIES EXPORT_NAME core)  # grainlab::core
set(grainlab_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/grainlab)
install(EXPORT grainlabTargets NAMESPACE grainlab:: DESTINATION ${grainlab_cmake_dir})
configure_package_config_file(cmake/grainlabConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/grainlabConfig.cmake
  INSTALL_DESTINATION ${grainlab_cmake_dir}
  PATH_VARS GRAINLAB_PLUGIN_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/grainlabConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/grainlabConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/grainlabConfigVersion.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GrainlabPlugin.cmake
  DESTINATION ${grainlab_cmake_dir})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/grainlab/CMakeLists.txt)
  add_subdirectory(grainlab)
endif()
install(DIRECTORY experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/grainlab)

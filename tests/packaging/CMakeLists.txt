# Installs this build into a temporary prefix, builds the documented example plugin
# (docs/writing-a-plugin.md) out of tree against it, and loads it with the installed
# grainlab and with a consumer program. Needs the whole tree built (cmake --install).
add_test(NAME packaging_out_of_tree
  COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.sh
          ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(packaging_out_of_tree PROPERTIES LABELS packaging TIMEOUT 180)

# core_to_core: what a cache line costs to move between two CPUs (compare_liggghts.sh
# prints it beside the ratios: the second thread's gain follows it).
find_package(Threads REQUIRED)
add_executable(core_to_core core_to_core.cpp)
target_link_libraries(core_to_core PRIVATE Threads::Threads)
target_compile_options(core_to_core PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(core_to_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

grainlab_add_plugin(servo/wall_force SOURCES wall_force.cpp)

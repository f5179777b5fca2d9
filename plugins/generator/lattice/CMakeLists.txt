grainlab_add_plugin(generator/lattice SOURCES lattice.cpp)

grainlab_add_plugin(generator/random_loose SOURCES random_loose.cpp psd.cpp)

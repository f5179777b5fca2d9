grainlab_add_plugin(sink/sff SOURCES sff.cpp LIBRARIES grainlab_micromech)

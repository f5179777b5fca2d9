grainlab_add_plugin(drag/gidaspow SOURCES gidaspow.cpp plugin.cpp)

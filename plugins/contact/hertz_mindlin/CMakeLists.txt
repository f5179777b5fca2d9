grainlab_add_plugin(contact/hertz_mindlin SOURCES hertz_mindlin.cpp plugin.cpp)

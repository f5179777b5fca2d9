grainlab_add_plugin(contact/epsd_rolling SOURCES epsd_rolling.cpp plugin.cpp)

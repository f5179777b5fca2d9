grainlab_add_plugin(sink/time_series SOURCES time_series.cpp)

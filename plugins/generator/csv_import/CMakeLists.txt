grainlab_add_plugin(generator/csv_import SOURCES csv_import.cpp)

grainlab_add_plugin(sink/macro_stress SOURCES macro_stress.cpp macro_measures.cpp
  LIBRARIES grainlab_servo_common grainlab_micromech)

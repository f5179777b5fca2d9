# Micromechanics: the math on synthetic contact sets, and the four sinks end to end.
grainlab_add_test(micromech_math
  SOURCES test_anisotropy.cpp test_stress.cpp test_strong_weak.cpp
  LIBRARIES grainlab_micromech TIMEOUT 60)
grainlab_add_test(micromech_sinks
  SOURCES test_sinks.cpp
  LIBRARIES grainlab_micromech TIMEOUT 60)

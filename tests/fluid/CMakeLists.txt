grainlab_add_test(fluid_tests SOURCES test_lumped_undrained.cpp ../engine/engine_fixture.cpp)

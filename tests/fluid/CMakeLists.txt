grainlab_add_test(fluid_tests SOURCES test_lumped_undrained.cpp test_uniform_flow.cpp ../engine/engine_fixture.cpp)

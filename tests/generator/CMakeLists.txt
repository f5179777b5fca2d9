# Generator plugins: the particles they place, checked against the geometry and the contacts
# the engine then finds.
grainlab_add_test(generator_tests SOURCES test_lattice.cpp ../engine/engine_fixture.cpp)

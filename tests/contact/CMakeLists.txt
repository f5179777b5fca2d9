# Contact plugins: physics checks through the DemEngine, and kernel checks on hand-made
# batches. Plugins are loaded from the build tree (GRAINLAB_TEST_PLUGIN_DIR).
grainlab_add_test(test_contact_hertz SOURCES test_hertz_impact.cpp TIMEOUT 60)
grainlab_add_test(test_contact_restitution SOURCES test_restitution.cpp LIBRARIES grainlab_contact_common TIMEOUT 60)
grainlab_add_test(test_contact_oblique SOURCES test_oblique.cpp TIMEOUT 60)
grainlab_add_test(test_contact_pair_materials SOURCES test_pair_materials.cpp TIMEOUT 60)
grainlab_add_test(test_contact_rolling SOURCES test_rolling.cpp TIMEOUT 60)
grainlab_add_test(test_contact_conservation SOURCES test_conservation.cpp TIMEOUT 120)
grainlab_add_test(test_contact_kernels SOURCES test_kernels.cpp TIMEOUT 60)

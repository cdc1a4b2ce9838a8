lf_add_test(lf_core_tests SOURCES core_test.cpp config_test.cpp threads_test.cpp DEPS lf::core)

lf_add_test(lf_experiment_tests SOURCES metrics_test.cpp DEPS lf::experiment LABELS data)

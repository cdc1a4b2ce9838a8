lf_add_test(lf_dist_tests SOURCES launch_test.cpp group_test.cpp DEPS lf::dist LABELS unit)

lf_add_test(lf_eval_tests SOURCES control_metrics_test.cpp DEPS lf::eval LABELS unit)

lf_add_test(lf_eval_tests SOURCES control_metrics_test.cpp DEPS lf::eval LABELS unit)

# InterCLIP evaluator parity: convert the golden evaluator.ckpt once per ctest run (fixture golden_evaluator).
include(${PROJECT_SOURCE_DIR}/tests/model/find_python_torch.cmake)
set(LF_GOLDEN_EVALUATOR_ARCHIVE ${CMAKE_BINARY_DIR}/golden/evaluator-tiny.pt)
add_test(NAME convert_golden_evaluator
         COMMAND ${LF_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/convert_intergen.py --kind interclip
                 ${LF_SHARED_DIR}/golden/intergen-tiny/evaluator.ckpt ${LF_GOLDEN_EVALUATOR_ARCHIVE})
set_tests_properties(convert_golden_evaluator PROPERTIES FIXTURES_SETUP golden_evaluator LABELS golden)
lf_add_test(lf_eval_evaluator_tests SOURCES evaluator_golden_test.cpp DEPS lf::eval lf::io LABELS golden
            FIXTURES golden_evaluator)
target_compile_definitions(lf_eval_evaluator_tests PRIVATE LF_GOLDEN_EVALUATOR_ARCHIVE="${LF_GOLDEN_EVALUATOR_ARCHIVE}")
lf_add_test(lf_eval_metrics_tests SOURCES metrics_test.cpp DEPS lf::eval lf::io LABELS golden)

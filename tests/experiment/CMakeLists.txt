lf_add_test(lf_experiment_tests SOURCES metrics_test.cpp DEPS lf::experiment LABELS data)
lf_add_test(lf_ablate_tests SOURCES ablate_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_evaluate_tests SOURCES evaluate_test.cpp DEPS lf::experiment LABELS golden
            FIXTURES "golden_tiny;golden_evaluator")
target_compile_definitions(lf_evaluate_tests PRIVATE
  LF_GOLDEN_TINY_ARCHIVE="${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt"
  LF_GOLDEN_EVALUATOR_ARCHIVE="${CMAKE_BINARY_DIR}/golden/evaluator-tiny.pt")
target_link_libraries(lf_evaluate_tests PRIVATE lf::dist)
if(TARGET lf_cli)  # the two-process run goes through the lf program and scripts/launch.sh
  target_compile_definitions(lf_evaluate_tests PRIVATE LF_CLI_PATH="$<TARGET_FILE:lf_cli>")
  add_dependencies(lf_evaluate_tests lf_cli)
endif()
lf_add_test(lf_builtin_model_tests SOURCES builtin_model_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_builtin_guidance_tests SOURCES builtin_guidance_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_heldout_tests SOURCES heldout_test.cpp DEPS lf::experiment LABELS data)
lf_add_test(lf_inference_tests SOURCES inference_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_long_take_tests SOURCES long_take_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_shipped_configs_tests SOURCES shipped_configs_test.cpp DEPS lf::experiment lf::train lf::data LABELS unit)
lf_add_test(lf_builtin_feet_tests SOURCES builtin_feet_test.cpp DEPS lf::experiment LABELS unit)
lf_add_test(lf_builtin_walk_tests SOURCES builtin_walk_test.cpp DEPS lf::experiment LABELS unit)

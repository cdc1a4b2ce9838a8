lf_add_test(lf_trajectory_tests SOURCES trajectory_test.cpp DEPS lf::guidance LABELS unit)
lf_add_test(lf_constraints_tests SOURCES constraints_test.cpp DEPS lf::guidance LABELS unit)
lf_add_test(lf_capsule_tests SOURCES capsule_test.cpp DEPS lf::guidance LABELS unit)
lf_add_test(lf_body_terms_tests SOURCES body_terms_test.cpp DEPS lf::guidance lf::eval lf::io LABELS golden)
lf_add_test(lf_pace_tests SOURCES pace_test.cpp DEPS lf::guidance lf::eval lf::model lf::io LABELS golden
            FIXTURES golden_tiny)
target_compile_definitions(lf_pace_tests PRIVATE LF_GOLDEN_TINY_ARCHIVE="${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt")
lf_add_test(lf_adapter_tests SOURCES adapter_test.cpp DEPS lf::guidance lf::model lf::io LABELS golden
            FIXTURES golden_tiny)
target_compile_definitions(lf_adapter_tests PRIVATE LF_GOLDEN_TINY_ARCHIVE="${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt")
lf_add_test(lf_group_tests SOURCES group_test.cpp DEPS lf::guidance LABELS unit)
lf_add_test(lf_steer_tests SOURCES steer_test.cpp DEPS lf::guidance lf::eval lf::model lf::io LABELS golden
            FIXTURES golden_tiny)
target_compile_definitions(lf_steer_tests PRIVATE LF_GOLDEN_TINY_ARCHIVE="${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt")
lf_add_test(lf_pace_edit_tests SOURCES pace_edit_test.cpp DEPS lf::guidance lf::io lf::kernels LABELS golden)
lf_add_test(lf_feet_tests SOURCES feet_test.cpp DEPS lf::guidance LABELS unit)
lf_add_test(lf_preset_tests SOURCES preset_test.cpp DEPS lf::guidance lf::io LABELS unit)

lf_add_test(lf_train_loss_tests SOURCES losses_test.cpp DEPS lf::train lf::model lf::io LABELS golden
            FIXTURES golden_tiny)
target_compile_definitions(lf_train_loss_tests PRIVATE LF_GOLDEN_TINY_ARCHIVE="${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt")
lf_add_test(lf_train_tests SOURCES trainer_test.cpp DEPS lf::train lf::model lf::io LABELS data)
lf_add_test(lf_mocap_training_tests SOURCES mocap_training_test.cpp DEPS lf::train lf::data lf::model lf::io LABELS data)

include(${CMAKE_CURRENT_SOURCE_DIR}/find_python_torch.cmake)

# Convert the golden Lightning checkpoint once per ctest run (fixture golden_tiny).
set(LF_GOLDEN_TINY_ARCHIVE ${CMAKE_BINARY_DIR}/golden/intergen-tiny.pt)
add_test(NAME convert_golden_tiny
         COMMAND ${LF_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/convert_intergen.py
                 ${LF_SHARED_DIR}/golden/intergen-tiny/checkpoint.ckpt ${LF_GOLDEN_TINY_ARCHIVE})
set_tests_properties(convert_golden_tiny PROPERTIES FIXTURES_SETUP golden_tiny LABELS golden)

lf_add_test(lf_model_tests SOURCES intergen_golden_test.cpp DEPS lf::model lf::io LABELS golden
            FIXTURES golden_tiny)
target_compile_definitions(lf_model_tests PRIVATE LF_GOLDEN_TINY_ARCHIVE="${LF_GOLDEN_TINY_ARCHIVE}")

lf_add_test(lf_model_unit_tests SOURCES allocator_test.cpp attention_test.cpp denoiser_test.cpp fused_ops_test.cpp DEPS lf::model LABELS unit)

# End-to-end tests of the lf CLI (the built program, run as a user would).
if(NOT TARGET lf_cli)
  return()  # apps not built (LF_BUILD_APPS=OFF)
endif()
lf_add_test(lf_cli_tests SOURCES cli_test.cpp DEPS lf::io LABELS golden)
target_compile_definitions(lf_cli_tests PRIVATE LF_CLI_PATH="$<TARGET_FILE:lf_cli>" LF_PYTHON="${LF_PYTHON}")
add_dependencies(lf_cli_tests lf_cli)
if(LF_HAVE_UTF8PROC)
  # Without utf8proc the tokenizer is exact for ASCII prompts only (docs/text.md).
  target_compile_definitions(lf_cli_tests PRIVATE LF_HAVE_UTF8PROC=1)
endif()
if(TARGET lf_opencv)
  target_compile_definitions(lf_cli_tests PRIVATE LF_HAVE_OPENCV=1)
endif()

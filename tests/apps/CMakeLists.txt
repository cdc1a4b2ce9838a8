# End-to-end tests of the lf CLI (the built program, run as a user would).
if(NOT TARGET lf_cli)
  return()  # apps not built (LF_BUILD_APPS=OFF)
endif()
lf_add_test(lf_cli_tests SOURCES cli_test.cpp cli_constraints_test.cpp cli_outputs_test.cpp cli_dist_test.cpp DEPS lf::io lf::dist LABELS golden)
target_compile_definitions(lf_cli_tests PRIVATE LF_CLI_PATH="$<TARGET_FILE:lf_cli>" LF_PYTHON="${LF_PYTHON}")
add_dependencies(lf_cli_tests lf_cli)
if(LF_HAVE_UTF8PROC)
  # Without utf8proc the tokenizer is exact for ASCII prompts only (docs/text.md).
  target_compile_definitions(lf_cli_tests PRIVATE LF_HAVE_UTF8PROC=1)
endif()
if(TARGET lf_opencv)
  target_compile_definitions(lf_cli_tests PRIVATE LF_HAVE_OPENCV=1)
endif()

# The CLI and a test binary must name libstdc++ before LibTorch (see tests/support/check_link_order.sh).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME Link.LibstdcxxIsSearchedBeforeLibtorch
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/support/check_link_order.sh
                   $<TARGET_FILE:lf_cli> $<TARGET_FILE:lf_cli_tests>)
  set_tests_properties(Link.LibstdcxxIsSearchedBeforeLibtorch PROPERTIES LABELS unit)
endif()

# lf_bench checks its flags before it builds or times anything (seconds, not the minutes of a run).
if(TARGET lf_bench)
  add_test(NAME Bench.ARepeatedVariantIsOneErrorBeforeAnyWork
           COMMAND lf_bench --sample-steps 50 --variants unguided,both,unguided)
  set_tests_properties(Bench.ARepeatedVariantIsOneErrorBeforeAnyWork PROPERTIES
                       PASS_REGULAR_EXPRESSION "lf_bench: error: lf_bench: --variants: 'unguided' is listed twice"
                       TIMEOUT 10 LABELS unit WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# Every shipped ablation runs as its docs write it: `lf ablate --config F --check` from the source root
# resolves each cell and finds every file it reads. Those reading ../shared are labelled data (skipped
# without the shared folder); those needing downloaded weights (weights/..., the paper_* studies on
# InterGen's checkpoint) are left out.
file(GLOB _lf_shipped_ablations "${PROJECT_SOURCE_DIR}/configs/ablate/*.yaml")
foreach(_cfg IN LISTS _lf_shipped_ablations)
  file(READ "${_cfg}" _text)
  if(_text MATCHES "base: *([^ \n]+)")
    file(READ "${PROJECT_SOURCE_DIR}/${CMAKE_MATCH_1}" _base)
    string(APPEND _text "${_base}")
  endif()
  if(_text MATCHES "weights/")
    continue()
  endif()
  get_filename_component(_name "${_cfg}" NAME_WE)
  file(RELATIVE_PATH _rel "${PROJECT_SOURCE_DIR}" "${_cfg}")
  add_test(NAME ShippedAblation.Check.${_name} COMMAND lf_cli ablate --config ${_rel} --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(_label unit)
  if(_text MATCHES "\\.\\./shared/")
    set(_label data)
  endif()
  set_tests_properties(ShippedAblation.Check.${_name} PROPERTIES LABELS ${_label} TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "resolve \\(")
endforeach()

# Tests: one binary per module, linking only that module (plus what its tests read) and
# lf_testing. Labels: unit (fast, no files), golden (reads ../shared goldens), data (reads real
# mocap in ../shared/data), slow. Run everything with: ctest --test-dir build
# An OBJECT library: its objects (and their static initialisers: the allocator tuning) are in every test binary.
add_library(lf_testing OBJECT support/testing.cpp)
target_link_libraries(lf_testing PUBLIC lf::core lf::io GTest::gtest GTest::gtest_main)
lf_target_defaults(lf_testing)
target_compile_definitions(lf_testing PUBLIC LF_SHARED_DIR="${LF_SHARED_DIR}"
                                             LF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(LF_TEST_TIMEOUT 300 CACHE STRING "seconds a test may run (scripts/sanitize.sh raises it: ASan is 10x slower)")

# lf_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [FIXTURES ...])  (FIXTURES = ctest FIXTURES_REQUIRED)
function(lf_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;FIXTURES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE lf_testing ${ARG_DEPS})
  lf_target_defaults(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  set(_fixture_props "")
  if(ARG_FIXTURES)
    set(_fixture_props FIXTURES_REQUIRED "${ARG_FIXTURES}")
  endif()
  # DISCOVERY_TIMEOUT: listing the tests of a sanitized binary that loads libtorch takes more than
  # the default 5 s on a busy 2-core machine (scripts/sanitize.sh stopped on it).
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${LF_TEST_TIMEOUT} ${_fixture_props})
endfunction()

foreach(mod core dist io motion text model diffusion data guidance eval render train experiment apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()

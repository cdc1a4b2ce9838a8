# apps/: thin programs over lf::experiment. `lf` is the one CLI; apps/bench holds the benchmarks.
add_subdirectory(lf)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

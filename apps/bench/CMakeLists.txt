add_executable(lf_bench bench.cpp)
target_link_libraries(lf_bench PRIVATE lf::experiment)
lf_target_defaults(lf_bench)

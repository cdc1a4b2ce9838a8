add_executable(lf_bench bench.cpp)
target_link_libraries(lf_bench PRIVATE lf::experiment)
lf_target_defaults(lf_bench)

add_executable(lf_bench_blocks blocks.cpp)
target_link_libraries(lf_bench_blocks PRIVATE lf::model)
lf_target_defaults(lf_bench_blocks)

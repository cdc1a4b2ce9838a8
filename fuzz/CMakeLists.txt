# fuzz/ — libFuzzer targets (LF_FUZZ=ON with clang; scripts/fuzz.sh builds and runs them). The lf
# libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined (set in the top-level
# CMakeLists.txt); each target links libFuzzer's main.
foreach(t npy bvh config trajectory tokenizer)
  add_executable(lf_fuzz_${t} ${t}_fuzz.cpp)
  target_link_libraries(lf_fuzz_${t} PRIVATE lf::io lf::guidance lf::text)
  target_compile_options(lf_fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
  target_link_options(lf_fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
  target_include_directories(lf_fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()

lf_add_library(core
  SOURCES config.cpp cuda_graph.cpp error.cpp interrupt.cpp log.cpp profile.cpp progress.cpp random.cpp shapes.cpp strings.cpp
    threads.cpp allocator.cpp
  DEPS lf_torch lf_fmt
  PRIVATE_DEPS lf_torch_cuda ${CMAKE_DL_LIBS})
# The CUDA headers stay in this one source (not in a unity batch with the others).
set_source_files_properties(cuda_graph.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The git commit the build is made from, refreshed at every build (lf::git_commit()).
set(LF_GIT_VERSION_H ${PROJECT_BINARY_DIR}/generated/lf_git_version.h)
add_custom_target(lf_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${LF_GIT_VERSION_H} -P ${PROJECT_SOURCE_DIR}/third_party/git_version.cmake
  BYPRODUCTS ${LF_GIT_VERSION_H}
  COMMENT "lf: git commit for reports")
add_dependencies(lf_core lf_git_version)
target_include_directories(lf_core PRIVATE ${PROJECT_BINARY_DIR}/generated)
set_source_files_properties(shapes.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

lf_add_library(core
  SOURCES config.cpp cuda_graph.cpp error.cpp log.cpp progress.cpp random.cpp shapes.cpp strings.cpp
  DEPS lf_torch lf_fmt
  PRIVATE_DEPS lf_torch_cuda)
# The CUDA headers stay in this one source (not in a unity batch with the others).
set_source_files_properties(cuda_graph.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

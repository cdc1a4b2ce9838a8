lf_add_library(kernels
  SOURCES adapter_ops.cpp fused_ops.cpp pace_ops.cpp
  DEPS lf::core)

# lf's CUDA kernels (third_party/dependencies.cmake decides LF_HAVE_LF_KERNELS): a library of their
# own, compiled by nvcc with no LibTorch header, called through fused_ops.cpp.
if(LF_HAVE_LF_KERNELS)
  add_library(lf_kernels_cuda STATIC cuda/adapter.cu cuda/adaln.cu cuda/elementwise.cu cuda/pace.cu)
  target_include_directories(lf_kernels_cuda PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(lf_kernels_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-O3 -Xptxas=-warn-spills>)
  set_target_properties(lf_kernels_cuda PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                   CUDA_ARCHITECTURES "${LF_CUDA_ARCHITECTURES}")
  if(TARGET CUDA::cudart)
    target_link_libraries(lf_kernels_cuda PUBLIC CUDA::cudart)
  endif()
  target_link_libraries(lf_kernels PRIVATE lf_kernels_cuda lf_torch_cuda)
  target_compile_definitions(lf_kernels PRIVATE LF_HAVE_LF_KERNELS=1)
endif()

lf_add_library(model
  SOURCES blocks.cpp config.cpp denoiser.cpp inference.cpp intergen.cpp
  DEPS lf::core lf::text lf::kernels)

lf_add_library(model
  SOURCES blocks.cpp config.cpp denoiser.cpp intergen.cpp
  DEPS lf::core lf::text)

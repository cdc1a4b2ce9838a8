lf_add_library(diffusion
  SOURCES config.cpp sampler.cpp schedule.cpp
  DEPS lf::core)

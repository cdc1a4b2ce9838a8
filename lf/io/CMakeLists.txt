lf_add_library(io
  SOURCES atomic_file.cpp npy.cpp
  DEPS lf::core
  PRIVATE_DEPS lf_yaml)

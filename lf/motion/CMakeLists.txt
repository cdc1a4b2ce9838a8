lf_add_library(motion
  SOURCES features.cpp normalizer.cpp preprocess.cpp rotation.cpp skeleton.cpp
  DEPS lf::core lf::io)

lf_add_library(motion
  SOURCES capsule.cpp features.cpp normalizer.cpp preprocess.cpp rotation.cpp skeleton.cpp temporal.cpp
  DEPS lf::core lf::io)

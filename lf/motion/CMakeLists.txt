lf_add_library(motion
  SOURCES bone_lengths.cpp capsule.cpp features.cpp normalizer.cpp preprocess.cpp rotation.cpp skeleton.cpp temporal.cpp
  DEPS lf::core lf::io)

lf_add_library(io
  SOURCES atomic_file.cpp bvh.cpp checkpoint.cpp gzip.cpp json.cpp npy.cpp sha256.cpp tar.cpp yaml_config.cpp yaml_doc.cpp
  DEPS lf::core
  PRIVATE_DEPS lf_yaml ZLIB::ZLIB)

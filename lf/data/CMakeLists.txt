lf_add_library(data
  SOURCES bvh_export.cpp bvh_export_sources.cpp bvh_fk.cpp bvh_to_smpl.cpp interhuman.cpp
  DEPS lf::core lf::io lf::motion)

lf_add_library(data
  SOURCES bvh_fk.cpp bvh_to_smpl.cpp interhuman.cpp
  DEPS lf::core lf::io lf::motion)

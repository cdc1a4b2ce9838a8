lf_add_library(data
  SOURCES bvh_export.cpp bvh_export_sources.cpp bvh_fk.cpp bvh_to_smpl.cpp cleanup.cpp interhuman.cpp joint_map.cpp mocap_set.cpp
          mocap_set_write.cpp pairing.cpp prompts.cpp sbu.cpp
  DEPS lf::core lf::io lf::motion)

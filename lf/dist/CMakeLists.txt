lf_add_library(dist
  SOURCES launch.cpp group.cpp
  DEPS lf::core
  PRIVATE_DEPS lf_c10d)
# The c10d headers stay in their one source (USE_C10D_GLOO / _NCCL must not reach other files).
set_source_files_properties(group.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

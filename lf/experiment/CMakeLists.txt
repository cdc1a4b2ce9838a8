lf_add_library(experiment
  SOURCES config_json.cpp generate.cpp metrics.cpp pipeline.cpp verify.cpp
  DEPS lf::core lf::io lf::motion lf::text lf::model lf::diffusion lf::guidance lf::eval)
target_compile_definitions(lf_experiment PRIVATE LF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

lf_add_library(experiment
  SOURCES ablate.cpp config_json.cpp evaluate.cpp evaluate_report.cpp followers.cpp generate.cpp heldout.cpp long_take.cpp metrics.cpp pipeline.cpp tables.cpp verify.cpp verify_eval.cpp verify_losses.cpp
  DEPS lf::core lf::dist lf::io lf::motion lf::text lf::model lf::diffusion lf::guidance lf::eval lf::render lf::data lf::train)
target_compile_definitions(lf_experiment PRIVATE LF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

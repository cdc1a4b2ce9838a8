lf_add_library(eval
  SOURCES control_metrics.cpp evaluator.cpp metrics.cpp
  DEPS lf::core lf::motion lf::text lf::model
  PRIVATE_DEPS Eigen3::Eigen)

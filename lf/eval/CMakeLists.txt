lf_add_library(eval
  SOURCES control_metrics.cpp
  DEPS lf::core lf::motion)

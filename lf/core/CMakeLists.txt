lf_add_library(core
  SOURCES config.cpp error.cpp log.cpp progress.cpp random.cpp shapes.cpp strings.cpp
  DEPS lf_torch lf_fmt)

lf_add_library(train
  SOURCES clip_data.cpp losses.cpp step_draws.cpp train_config.cpp trainer.cpp
  DEPS lf::core lf::dist lf::io lf::motion lf::model lf::diffusion lf::data)

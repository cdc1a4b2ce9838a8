lf_add_test(lf_diffusion_tests
  SOURCES config_test.cpp sampler_test.cpp schedule_test.cpp
  DEPS lf::diffusion lf::io
  LABELS unit golden)

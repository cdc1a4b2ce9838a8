lf_add_test(lf_motion_tests
  SOURCES bone_lengths_test.cpp features_test.cpp preprocess_unit_test.cpp rotation_test.cpp skeleton_test.cpp
  DEPS lf::motion
  LABELS unit)
lf_add_test(lf_motion_golden_tests
  SOURCES normalizer_test.cpp preprocess_golden_test.cpp
  DEPS lf::motion lf::io
  LABELS golden data)

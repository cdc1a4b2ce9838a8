lf_add_test(lf_data_tests SOURCES bvh_smpl_test.cpp interhuman_test.cpp DEPS lf::data lf::io lf::motion LABELS data)

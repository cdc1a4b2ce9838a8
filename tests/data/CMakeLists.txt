lf_add_test(lf_data_tests SOURCES bvh_smpl_test.cpp interhuman_test.cpp DEPS lf::data lf::io lf::motion LABELS data)
lf_add_test(lf_bvh_export_tests SOURCES bvh_export_test.cpp DEPS lf::data lf::io lf::motion LABELS data)

lf_add_test(lf_data_tests SOURCES bvh_smpl_test.cpp interhuman_test.cpp DEPS lf::data lf::io lf::motion LABELS data)
lf_add_test(lf_bvh_export_tests SOURCES bvh_export_test.cpp DEPS lf::data lf::io lf::motion LABELS data)
lf_add_test(lf_mocap_data_tests SOURCES mocap_sources_test.cpp mocap_set_test.cpp DEPS lf::data lf::io lf::motion LABELS data)

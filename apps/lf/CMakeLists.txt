add_executable(lf_cli main.cpp cli.cpp cmd_ablate.cpp cmd_dataset.cpp cmd_eval.cpp cmd_export.cpp cmd_generate.cpp cmd_heldout.cpp cmd_info.cpp
               cmd_render.cpp cmd_train.cpp cmd_verify.cpp)
set_target_properties(lf_cli PROPERTIES OUTPUT_NAME lf)
target_link_libraries(lf_cli PRIVATE lf::experiment)
lf_target_defaults(lf_cli)

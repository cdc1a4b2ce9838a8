lf_add_test(lf_render_tests SOURCES render_test.cpp DEPS lf::render lf::io lf::motion LABELS unit)
if(TARGET lf_opencv)
  # The tests decode the written MP4 / PNG files back with OpenCV.
  target_link_libraries(lf_render_tests PRIVATE lf_opencv)
  target_compile_definitions(lf_render_tests PRIVATE LF_HAVE_OPENCV=1)
endif()

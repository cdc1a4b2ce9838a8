# lf::render — plots, skeleton videos and contact sheets. OpenCV is optional: without it the
# library still builds and every drawing function throws lf::Error (render_available() is false).
set(_lf_render_private "")
if(TARGET lf_opencv)
  set(_lf_render_private lf_opencv)
endif()
lf_add_library(render
  SOURCES plot.cpp scene.cpp skeleton_video.cpp
  DEPS lf::core lf::io lf::motion
  PRIVATE_DEPS ${_lf_render_private})
if(TARGET lf_opencv)
  target_compile_definitions(lf_render PRIVATE LF_HAVE_OPENCV=1)
endif()

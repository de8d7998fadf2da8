# module viz: offscreen MuJoCo rendering (headless EGL) and video/PNG writing; depends on env only.
# Only libEGL is linked: MuJoCo loads the OpenGL functions through the current EGL context.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
find_library(CFGAIL_EGL_LIBRARY EGL REQUIRED)
find_path(CFGAIL_EGL_INCLUDE_DIR EGL/egl.h REQUIRED)
cfgail_library(cfgail_viz
  SOURCES gl_context.cc renderer.cc png.cc video_writer.cc episode_video.cc
  DEPS cfgail_env ${CFGAIL_EGL_LIBRARY} PkgConfig::FFMPEG ZLIB::ZLIB)
target_include_directories(cfgail_viz PRIVATE ${CFGAIL_EGL_INCLUDE_DIR})

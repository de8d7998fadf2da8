# module viz: offscreen MuJoCo rendering (headless EGL) and video/PNG writing; depends on env only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
find_package(OpenGL REQUIRED COMPONENTS EGL)
cfgail_library(cfgail_viz
  SOURCES gl_context.cc renderer.cc png.cc video_writer.cc episode_video.cc
  DEPS cfgail_env OpenGL::EGL PkgConfig::FFMPEG ZLIB::ZLIB)

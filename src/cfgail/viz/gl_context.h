// viz/gl_context: a headless OpenGL context for MuJoCo's offscreen renderer, made with EGL: Mesa's
// surfaceless platform (llvmpipe on a machine without a display or GPU), else the first EGL device
// (a GPU driver's), else EGL's default display. No window, no X server. One context per object,
// current on the creating thread until another is made current; several may live at once.
#pragma once

#include <string>

namespace cfgail::viz {

class GlContext {
 public:
  // Creates the context and makes it current; throws Error naming the EGL step that failed.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context the calling thread's current one (a no-op where it is); throws Error if
  // EGL refuses (e.g. it is current on another thread).
  void MakeCurrent();

  // The EGL vendor and platform used, e.g. "Mesa Project (surfaceless)".
  const std::string& Description() const { return description_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace cfgail::viz

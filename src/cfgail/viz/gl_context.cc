#include "cfgail/viz/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <map>
#include <mutex>

#include "cfgail/core/error.h"

namespace cfgail::viz {
namespace {

// "<step> failed (EGL error 0x3001)"
Error EglError(const std::string& step) {
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(eglGetError()));
  return Error("offscreen rendering: " + step + " failed (EGL error " + code +
               "); a headless EGL needs Mesa's libegl-mesa0 and libgl1-mesa-dri or a GPU driver");
}

// The contexts alive on each display: EGL's displays are shared by the process and
// eglTerminate ends every context on one, so the last context to go terminates it.
std::mutex displays_lock;
std::map<EGLDisplay, int> contexts_of_display;

void HoldDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> hold(displays_lock);
  ++contexts_of_display[display];
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> hold(displays_lock);
  if (--contexts_of_display[display] > 0) return;
  contexts_of_display.erase(display);
  eglTerminate(display);
}

// An initialised display: Mesa surfaceless, else the first device, else the default display.
EGLDisplay OpenDisplay(std::string& platform) {
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  EGLint major = 0, minor = 0;
  // mesa's surfaceless platform: no display server, llvmpipe without a GPU
  if (get_platform_display) {
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
      platform = "surfaceless";
      return d;
    }
  }
  // a device of a GPU driver's EGL
  if (get_platform_display && query_devices) {
    EGLDeviceEXT device;
    EGLint count = 0;
    if (query_devices(1, &device, &count) && count > 0) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
        platform = "device";
        return d;
      }
    }
  }
  // the default display
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) throw EglError("eglInitialize");
  platform = "default";
  return d;
}

}  // namespace

GlContext::GlContext() {
  std::string platform;
  EGLDisplay display = OpenDisplay(platform);
  HoldDisplay(display);
  display_ = display;
  // an RGBA8 + depth + stencil desktop-OpenGL config (of pbuffers: no window exists); MuJoCo
  // renders into its own framebuffer
  // one attribute and its value per line
  // clang-format off
  const EGLint attributes[] = {
      EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
      EGL_DEPTH_SIZE, 24,
      EGL_STENCIL_SIZE, 8,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
      EGL_NONE};
  // clang-format on
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &count) || count < 1) {
    ReleaseDisplay(display);
    throw EglError("eglChooseConfig (pbuffer, RGBA8, depth 24, stencil 8, OpenGL)");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    ReleaseDisplay(display);
    throw EglError("eglBindAPI(OpenGL)");
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    ReleaseDisplay(display);
    throw EglError("eglCreateContext");
  }
  context_ = context;
  // no surface: MuJoCo draws into its offscreen framebuffer object
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    ReleaseDisplay(display);
    throw EglError("eglMakeCurrent");
  }
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  description_ = std::string(vendor ? vendor : "unknown vendor") + " (" + platform + ")";
}

GlContext::~GlContext() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display_, context_);
  ReleaseDisplay(display_);
}

void GlContext::MakeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw EglError("eglMakeCurrent");
  }
}

}  // namespace cfgail::viz

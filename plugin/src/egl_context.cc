#include "forager/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <vector>

namespace forager {
namespace {

// Displays are shared per platform in EGL: terminate one only when its last user goes.
std::mutex& DisplayMutex() {
  static std::mutex mu;
  return mu;
}
std::map<EGLDisplay, int>& DisplayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

bool HasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

std::string Failed(const char* call) {
  return std::string(call) + " failed: " + EglErrorName(eglGetError());
}

// Tries the EGL devices in order, skipping software ones; EGL_NO_DISPLAY when none works.
EGLDisplay DeviceDisplay(std::string* note) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_EXT_device_enumeration") &&
      !HasExtension(client, "EGL_EXT_device_base")) {
    *note = "no EGL_EXT_device_enumeration";
    return EGL_NO_DISPLAY;
  }
  if (!HasExtension(client, "EGL_EXT_platform_device")) {
    *note = "no EGL_EXT_platform_device";
    return EGL_NO_DISPLAY;
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!query_devices || !query_string || !get_display) {
    *note = "device functions not found";
    return EGL_NO_DISPLAY;
  }
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count <= 0) {
    *note = "eglQueryDevicesEXT found no device";
    return EGL_NO_DISPLAY;
  }
  std::vector<EGLDeviceEXT> devices(count);
  if (!query_devices(count, devices.data(), &count)) {
    *note = Failed("eglQueryDevicesEXT");
    return EGL_NO_DISPLAY;
  }
  for (EGLint i = 0; i < count; ++i) {
    const char* ext = query_string(devices[i], EGL_EXTENSIONS);
    // Mesa lists llvmpipe as a device too; the surfaceless platform serves it as well.
    if (HasExtension(ext, "EGL_MESA_device_software")) continue;
    EGLDisplay dpy = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (dpy == EGL_NO_DISPLAY) continue;
    EGLint major, minor;
    if (eglInitialize(dpy, &major, &minor)) {
      *note = "device " + std::to_string(i);
      return dpy;
    }
  }
  *note = "no hardware EGL device initialised";
  return EGL_NO_DISPLAY;
}

EGLDisplay SurfacelessDisplay(std::string* note) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    *note = "no EGL_MESA_platform_surfaceless";
    return EGL_NO_DISPLAY;
  }
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) {
    *note = "eglGetPlatformDisplayEXT not found";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) {
    *note = Failed("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
    return EGL_NO_DISPLAY;
  }
  EGLint major, minor;
  if (!eglInitialize(dpy, &major, &minor)) {
    *note = Failed("eglInitialize(surfaceless)");
    return EGL_NO_DISPLAY;
  }
  *note = "Mesa surfaceless";
  return dpy;
}

EGLDisplay DefaultDisplay(std::string* note) {
  EGLDisplay dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (dpy == EGL_NO_DISPLAY) {
    *note = Failed("eglGetDisplay(EGL_DEFAULT_DISPLAY)");
    return EGL_NO_DISPLAY;
  }
  EGLint major, minor;
  if (!eglInitialize(dpy, &major, &minor)) {
    *note = Failed("eglInitialize(default display)");
    return EGL_NO_DISPLAY;
  }
  *note = "default display";
  return dpy;
}

}  // namespace

std::string EglErrorName(int code) {
  const char* name = "unknown EGL error";
  switch (code) {
    case EGL_SUCCESS: name = "EGL_SUCCESS"; break;
    case EGL_NOT_INITIALIZED: name = "EGL_NOT_INITIALIZED"; break;
    case EGL_BAD_ACCESS: name = "EGL_BAD_ACCESS"; break;
    case EGL_BAD_ALLOC: name = "EGL_BAD_ALLOC"; break;
    case EGL_BAD_ATTRIBUTE: name = "EGL_BAD_ATTRIBUTE"; break;
    case EGL_BAD_CONTEXT: name = "EGL_BAD_CONTEXT"; break;
    case EGL_BAD_CONFIG: name = "EGL_BAD_CONFIG"; break;
    case EGL_BAD_CURRENT_SURFACE: name = "EGL_BAD_CURRENT_SURFACE"; break;
    case EGL_BAD_DISPLAY: name = "EGL_BAD_DISPLAY"; break;
    case EGL_BAD_SURFACE: name = "EGL_BAD_SURFACE"; break;
    case EGL_BAD_MATCH: name = "EGL_BAD_MATCH"; break;
    case EGL_BAD_PARAMETER: name = "EGL_BAD_PARAMETER"; break;
    case EGL_BAD_NATIVE_PIXMAP: name = "EGL_BAD_NATIVE_PIXMAP"; break;
    case EGL_BAD_NATIVE_WINDOW: name = "EGL_BAD_NATIVE_WINDOW"; break;
    case EGL_CONTEXT_LOST: name = "EGL_CONTEXT_LOST"; break;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s (0x%04X)", name, static_cast<unsigned>(code));
  return buf;
}

std::unique_ptr<EglContext> EglContext::Create(std::string* error) {
  // Pick the display.
  const char* forced = std::getenv("FORAGER_EGL_PLATFORM");
  const std::string want = forced ? forced : "";
  if (!want.empty() && want != "device" && want != "surfaceless" && want != "default") {
    *error = "FORAGER_EGL_PLATFORM must be device, surfaceless or default, got '" + want + "'";
    return nullptr;
  }
  EGLDisplay dpy = EGL_NO_DISPLAY;
  std::string note, notes;
  if (want.empty() || want == "device") {
    dpy = DeviceDisplay(&note);
    if (dpy == EGL_NO_DISPLAY) notes += "device: " + note + "; ";
  }
  if (dpy == EGL_NO_DISPLAY && (want.empty() || want == "surfaceless")) {
    dpy = SurfacelessDisplay(&note);
    if (dpy == EGL_NO_DISPLAY) notes += "surfaceless: " + note + "; ";
  }
  if (dpy == EGL_NO_DISPLAY && (want.empty() || want == "default")) {
    dpy = DefaultDisplay(&note);
    if (dpy == EGL_NO_DISPLAY) notes += "default: " + note + "; ";
  }
  if (dpy == EGL_NO_DISPLAY) {
    *error = "no EGL display (" + notes + "is Mesa's libegl-mesa0 or an NVIDIA driver installed?)";
    return nullptr;
  }
  std::unique_ptr<EglContext> ctx(new EglContext);
  ctx->display_ = dpy;
  {
    std::lock_guard<std::mutex> lock(DisplayMutex());
    ++DisplayUsers()[dpy];
  }
  const std::string platform = note;

  // Desktop OpenGL, not GLES.
  const char* dpy_ext = eglQueryString(dpy, EGL_EXTENSIONS);
  if (!dpy_ext) {
    *error = Failed("eglQueryString(EGL_EXTENSIONS)");
    return nullptr;
  }
  if (!HasExtension(dpy_ext, "EGL_KHR_surfaceless_context")) {
    *error = "the EGL display (" + platform + ") lacks EGL_KHR_surfaceless_context";
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *error = Failed("eglBindAPI(EGL_OPENGL_API)");
    return nullptr;
  }

  // Any RGBA8 config that renders desktop GL; MuJoCo renders into its own framebuffer objects,
  // so the config's surface types and buffers do not matter.
  const EGLint config_attribs[] = {EGL_RED_SIZE,        8,
                                   EGL_GREEN_SIZE,      8,
                                   EGL_BLUE_SIZE,       8,
                                   EGL_ALPHA_SIZE,      8,
                                   EGL_DEPTH_SIZE,      24,
                                   EGL_STENCIL_SIZE,    8,
                                   EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER,
                                   EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE,    EGL_PBUFFER_BIT,
                                   EGL_NONE};
  EGLConfig config;
  EGLint num_configs = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &num_configs)) {
    *error = Failed("eglChooseConfig");
    return nullptr;
  }
  if (num_configs < 1) {
    // Some drivers list no pbuffer config with depth and stencil; MuJoCo needs neither here.
    const EGLint fallback[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                               EGL_DONT_CARE, EGL_NONE};
    if (!eglChooseConfig(dpy, fallback, &config, 1, &num_configs)) {
      *error = Failed("eglChooseConfig(fallback)");
      return nullptr;
    }
    if (num_configs < 1) {
      *error = "eglChooseConfig: no EGL config renders desktop OpenGL on " + platform;
      return nullptr;
    }
  }

  // OpenGL compatibility profile: MuJoCo 2.2.2's renderer needs the fixed-function pipeline.
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 2,
                                    EGL_CONTEXT_MINOR_VERSION, 0,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) {
    *error = Failed("eglCreateContext(OpenGL compatibility profile)");
    return nullptr;
  }
  ctx->context_ = context;
  if (!ctx->MakeCurrent(error)) return nullptr;

  EGLint major = 0, minor = 0;
  eglQueryContext(dpy, context, EGL_CONTEXT_CLIENT_VERSION, &major);
  const char* version = eglQueryString(dpy, EGL_VERSION);
  const auto gl_string = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  ctx->description_ = std::string("EGL ") + (version ? version : "?") + ", " + platform +
                      "; OpenGL " + gl_string(GL_VERSION) + ", " + gl_string(GL_RENDERER);
  (void)minor;
  return ctx;
}

std::shared_ptr<EglContext> EglContext::ForThisThread(std::string* error) {
  thread_local std::shared_ptr<EglContext> context;
  if (!context) {
    std::unique_ptr<EglContext> made = Create(error);
    if (!made) return nullptr;
    context = std::move(made);
  }
  return context;
}

EglContext::~EglContext() {
  EGLDisplay dpy = static_cast<EGLDisplay>(display_);
  if (dpy == EGL_NO_DISPLAY) return;
  if (context_) {
    if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
      eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(dpy, static_cast<EGLContext>(context_));
  }
  std::lock_guard<std::mutex> lock(DisplayMutex());
  if (--DisplayUsers()[dpy] == 0) {
    DisplayUsers().erase(dpy);
    eglTerminate(dpy);
  }
}

bool EglContext::MakeCurrent(std::string* error) const {
  EGLContext context = static_cast<EGLContext>(context_);
  // The bound API is per thread: this thread may never have chosen desktop OpenGL.
  if (eglQueryAPI() != EGL_OPENGL_API && !eglBindAPI(EGL_OPENGL_API)) {
    *error = Failed("eglBindAPI(EGL_OPENGL_API)");
    return false;
  }
  if (eglGetCurrentContext() == context) return true;
  if (!eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                      context)) {
    *error = Failed("eglMakeCurrent(surfaceless)");
    return false;
  }
  return true;
}

}  // namespace forager

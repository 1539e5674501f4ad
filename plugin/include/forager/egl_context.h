// A headless OpenGL context through EGL, for offscreen rendering with MuJoCo (mjr_*).
//
// The display comes from, in this order: an EGL device that is not a software renderer
// (EGL_EXT_device_enumeration + EGL_EXT_platform_device: the NVIDIA driver, or Mesa on a DRM
// GPU), else Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA: llvmpipe on a machine
// without a GPU; no environment variable needed), else the default display. The environment
// variable FORAGER_EGL_PLATFORM=device|surfaceless|default forces one of them.
//
// The context is desktop OpenGL, compatibility profile (MuJoCo 2.2.2's renderer uses the fixed
// function pipeline), made current without any surface (EGL_KHR_surfaceless_context): MuJoCo
// renders into its own offscreen framebuffer. Every EGL call is checked; a failure is reported
// with the call's name and the EGL error code.
#ifndef FORAGER_EGL_CONTEXT_H_
#define FORAGER_EGL_CONTEXT_H_

#include <memory>
#include <string>

namespace forager {

class EglContext {
 public:
  // Creates the display and context and makes the context current on the calling thread.
  // Returns nullptr with a message in *error (naming the failed EGL call and its error code)
  // on failure.
  static std::unique_ptr<EglContext> Create(std::string* error);

  // The calling thread's context, shared by everything that renders on this thread and kept
  // until the thread ends; created (and made current) by the first call. Renderers use this,
  // not Create: llvmpipe keeps the machine code it compiles for a context's shaders in
  // executable memory that destroying the context does not give back (12 kB for every
  // SphericalRenderer made and destroyed, measured in the process's resident size), so a
  // process that makes renderers again and again (tests, forager bench) must not make contexts
  // again and again. nullptr with a message in *error, as Create.
  static std::shared_ptr<EglContext> ForThisThread(std::string* error);

  // Releases the context (if current on this thread) and destroys it; the display is
  // terminated when the last EglContext on it goes.
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes this context current on the calling thread (a no-op when it already is). Returns
  // false with a message on failure.
  bool MakeCurrent(std::string* error) const;

  // Which platform and renderer were chosen, e.g.
  // "EGL 1.5, Mesa surfaceless; OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6, llvmpipe".
  const std::string& description() const { return description_; }

 private:
  EglContext() = default;

  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

// The name of an EGL error code, e.g. "EGL_BAD_MATCH (0x3009)".
std::string EglErrorName(int code);

}  // namespace forager

#endif  // FORAGER_EGL_CONTEXT_H_

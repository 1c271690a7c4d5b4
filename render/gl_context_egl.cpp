// EGL backend of GlContext: an OpenGL 3.3 core-profile context on Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless), made current with no surface (EGL_KHR_surfaceless_context);
// the renderer draws into its own framebuffer objects. Without a render node (/dev/dri) Mesa
// runs it on llvmpipe, as OSMesa; with one, on that GPU's driver.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "render/gl_context_backend.h"

namespace gesturelab::render {

namespace {

constexpr const char* kSubject = "EGL";

std::string eglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default: {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(code));
      return std::string("EGL error ") + hex;
    }
  }
}

// A RenderError for the EGL call `what` that just failed, with eglGetError's name.
RenderError eglFailure(const std::string& what) {
  return RenderError(kSubject, what + " failed: " + eglErrorName(eglGetError()));
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name)) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The initialised surfaceless display, shared by every EglContext of the process (EGL returns
// the same EGLDisplay for the same platform arguments) and kept initialised until the process
// ends: eglTerminate would end every context on it, unload Mesa's driver (dlclose: whatever the
// driver still held could then no longer be told from a leak by LeakSanitizer) and make the next
// context load it again. The contexts themselves are destroyed with their EglContext.
class EglDisplay {
 public:
  // The display, initialised at the first call that succeeds. Throws RenderError ("EGL").
  static const EglDisplay& get() {
    static std::mutex mutex;
    static const EglDisplay* display = nullptr;  // never deleted: see above
    const std::lock_guard lock(mutex);
    if (!display) display = new EglDisplay();
    return *display;
  }
  EglDisplay(const EglDisplay&) = delete;
  EglDisplay& operator=(const EglDisplay&) = delete;

  EGLDisplay handle() const { return display_; }

 private:
  EglDisplay() {
    // Client extensions (EGL_EXT_client_extensions): a query on EGL_NO_DISPLAY.
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless")) {
      throw RenderError(kSubject, "no EGL_MESA_platform_surfaceless (client extensions: " +
                                      std::string(client ? client : "none") + ")");
    }
    display_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw eglFailure("eglGetPlatformDisplay (surfaceless)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw eglFailure("eglInitialize (surfaceless)");
    const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
    if (!hasExtension(ext, "EGL_KHR_surfaceless_context") ||
        !hasExtension(ext, "EGL_KHR_no_config_context")) {
      eglTerminate(display_);
      throw RenderError(kSubject,
                        "the surfaceless display lacks EGL_KHR_surfaceless_context or "
                        "EGL_KHR_no_config_context");
    }
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
};

class EglContext final : public GlContext {
 public:
  EglContext() : display_(&EglDisplay::get()) {
    gl_api::load();  // the gl* table: checkDispatch and the renderer call through it
    if (!eglBindAPI(EGL_OPENGL_API)) throw eglFailure("eglBindAPI (OpenGL)");
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              3,
                              EGL_CONTEXT_MINOR_VERSION,
                              3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    // EGL_KHR_no_config_context: no config, as nothing is ever drawn to a surface.
    ctx_ = eglCreateContext(display_->handle(), EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT) {
      throw eglFailure("eglCreateContext (OpenGL 3.3 core profile, no config)");
    }
    try {
      makeCurrent();
      checkDispatch();
    } catch (...) {
      destroy();
      throw;
    }
    description_ = "EGL (surfaceless): " + detail::glString(GL_RENDERER) + ", OpenGL " +
                   detail::glString(GL_VERSION);
  }

  ~EglContext() override { destroy(); }

  void makeCurrent() override {
    if (detail::boundContext() == this) return;
    detail::setBoundContext(nullptr);
    // eglBindAPI is per thread: this may be a thread that never called it.
    if (!eglBindAPI(EGL_OPENGL_API)) throw eglFailure("eglBindAPI (OpenGL)");
    // EGL still counts ctx_ current when an OSMesa context took the thread's dispatch since, and
    // Mesa then treats eglMakeCurrent(ctx_) as a no-op: unbind first (Mesa's unbind leaves the
    // dispatch alone when it is not ctx_'s), so that the bind below is a real one.
    if (eglGetCurrentContext() == ctx_) {
      eglMakeCurrent(display_->handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    if (!eglMakeCurrent(display_->handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      throw eglFailure("eglMakeCurrent (no surface)");
    }
    detail::setBoundContext(this);
  }

  void release() override {
    if (detail::boundContext() != this) return;
    unbind();
  }

  std::string description() const override { return description_; }

 private:
  // The gl* functions this binary calls are libOSMesa's exports (render/gl_api.h), which
  // dispatch through Mesa's shared glapi. They reach this context only if the EGL vendor is
  // Mesa; another vendor (e.g. NVIDIA's libEGL_nvidia, via glvnd) keeps its own dispatch, and
  // the renderer would draw nothing. Compare the linked glGetString with the vendor's own.
  void checkDispatch() const {
    using GetString = const GLubyte* (*)(GLenum);
    const auto vendor_get_string = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
    const auto* linked = reinterpret_cast<const char*>(glGetString(GL_VERSION));  // the table's
    const auto* own =
        vendor_get_string ? reinterpret_cast<const char*>(vendor_get_string(GL_VERSION)) : nullptr;
    if (!linked || !own || std::strcmp(linked, own) != 0) {
      const char* vendor = eglQueryString(display_->handle(), EGL_VENDOR);
      throw RenderError(kSubject, std::string("the EGL vendor '") + (vendor ? vendor : "?") +
                                      "' does not serve the linked gl* entry points (Mesa's "
                                      "shared glapi): its context would receive no GL calls");
    }
  }

  void unbind() {
    eglMakeCurrent(display_->handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    // Whatever was bound here (this context, or an OSMesa context that took the thread since)
    // must be bound again before the next GL call.
    detail::setBoundContext(nullptr);
  }

  void destroy() {
    if (ctx_ == EGL_NO_CONTEXT) return;
    // EGL destroys a context only once it is current nowhere; unbind it if EGL still counts it
    // current here, even when an OSMesa context drew last.
    if (detail::boundContext() == this || eglGetCurrentContext() == ctx_) unbind();
    eglDestroyContext(display_->handle(), ctx_);
    ctx_ = EGL_NO_CONTEXT;
    detail::setBoundContext(nullptr);
  }

  const EglDisplay* display_;  // lives as long as the process
  EGLContext ctx_ = EGL_NO_CONTEXT;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(int width, int height) {
  if (width < 1 || height < 1) {
    throw RenderError(kSubject, "context size " + std::to_string(width) + "x" +
                                    std::to_string(height) + " is not positive");
  }
  return std::make_unique<EglContext>();
}

}  // namespace gesturelab::render

// OSMesa backend of GlContext (Mesa's off-screen interface; with Mesa >= 20 it is the gallium
// llvmpipe software rasteriser). Mesa 25.1 removed OSMesa; gl_context_egl.cpp is its successor.
#include <GL/osmesa.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "render/gl_context_backend.h"

namespace gesturelab::render {

namespace {

constexpr const char* kSubject = "OSMesa";

// The OSMesa functions this backend calls, from the library that gl_api loads (the gl* table
// is filled first, so a context made here can be drawn into at once).
struct OsMesaApi {
  decltype(&::OSMesaCreateContextAttribs) create_context_attribs;
  decltype(&::OSMesaMakeCurrent) make_current;
  decltype(&::OSMesaDestroyContext) destroy_context;

  // Loaded at the first call that succeeds. Throws RenderError ("OSMesa").
  static const OsMesaApi& get() {
    static const OsMesaApi api = [] {
      gl_api::load();
      return OsMesaApi{reinterpret_cast<decltype(&::OSMesaCreateContextAttribs)>(
                           gl_api::osmesaSymbol("OSMesaCreateContextAttribs")),
                       reinterpret_cast<decltype(&::OSMesaMakeCurrent)>(
                           gl_api::osmesaSymbol("OSMesaMakeCurrent")),
                       reinterpret_cast<decltype(&::OSMesaDestroyContext)>(
                           gl_api::osmesaSymbol("OSMesaDestroyContext"))};
    }();
    return api;
  }
};

struct OsMesaDeleter {
  void operator()(osmesa_context* ctx) const { OsMesaApi::get().destroy_context(ctx); }
};

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int width, int height) : width_(width), height_(height) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_.reset(api_.create_context_attribs(attribs, nullptr));
    if (!ctx_) {
      throw RenderError(kSubject, "cannot create an OpenGL 3.3 core-profile RGBA context");
    }
    buffer_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    makeCurrent();
    description_ = std::string(kSubject) + ": " + detail::glString(GL_RENDERER) + ", OpenGL " +
                   detail::glString(GL_VERSION);
  }

  ~OsMesaContext() override {
    release();
    ctx_.reset();
    // Destroying a context that is not current may rebind the thread's dispatch (Mesa saves and
    // restores the current context around it): make the next makeCurrent() bind again.
    detail::setBoundContext(nullptr);
  }

  void makeCurrent() override {
    if (detail::boundContext() == this) return;
    detail::setBoundContext(nullptr);
    if (!api_.make_current(ctx_.get(), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw RenderError(kSubject, "cannot make the context current (" + std::to_string(width_) +
                                      "x" + std::to_string(height_) + " RGBA buffer)");
    }
    detail::setBoundContext(this);
  }

  void release() override {
    if (detail::boundContext() != this) return;
    api_.make_current(nullptr, nullptr, 0, 0, 0);
    detail::setBoundContext(nullptr);
  }

  std::string description() const override { return description_; }

 private:
  const OsMesaApi& api_ = OsMesaApi::get();
  int width_, height_;
  std::vector<std::uint8_t> buffer_;  // the default framebuffer's colour buffer, RGBA8
  std::unique_ptr<osmesa_context, OsMesaDeleter> ctx_;  // declared after buffer_: freed first
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext(int width, int height) {
  if (width < 1 || height < 1) {
    throw RenderError(kSubject, "context size " + std::to_string(width) + "x" +
                                    std::to_string(height) + " is not positive");
  }
  // OSMESA_MAX_WIDTH/HEIGHT need a current context; Mesa's limit is the GL maximum viewport
  // (16384 for llvmpipe), and OSMesaMakeCurrent refuses anything larger, which makeCurrent()
  // reports.
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace gesturelab::render

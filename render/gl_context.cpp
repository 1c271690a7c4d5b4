// OSMesa backend of GlContext (Mesa's off-screen interface; with Mesa >= 20 it is the gallium
// llvmpipe software rasteriser).
#include "render/gl_context.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/error.h"

namespace gesturelab::render {

GlContext::~GlContext() = default;

namespace {

struct OsMesaDeleter {
  void operator()(osmesa_context* ctx) const {
    if (OSMesaGetCurrentContext() == ctx)
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx);
  }
};

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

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
    ctx_.reset(OSMesaCreateContextAttribs(attribs, nullptr));
    if (!ctx_) {
      throw RenderError("OSMesa: cannot create an OpenGL 3.3 core-profile RGBA context");
    }
    buffer_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    makeCurrent();
    description_ = "OSMesa: " + glString(GL_RENDERER) + ", OpenGL " + glString(GL_VERSION);
  }

  void makeCurrent() override {
    if (OSMesaGetCurrentContext() == ctx_.get()) return;
    if (!OSMesaMakeCurrent(ctx_.get(), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw RenderError("OSMesa: cannot make the context current (" + std::to_string(width_) + "x" +
                        std::to_string(height_) + " RGBA buffer)");
    }
  }

  void release() override {
    if (OSMesaGetCurrentContext() == ctx_.get()) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  }

  std::string description() const override { return description_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> buffer_;  // the default framebuffer's colour buffer, RGBA8
  std::unique_ptr<osmesa_context, OsMesaDeleter> ctx_;  // declared after buffer_: freed first
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext(int width, int height) {
  if (width < 1 || height < 1) {
    throw RenderError("OSMesa: context size " + std::to_string(width) + "x" +
                      std::to_string(height) + " is not positive");
  }
  // OSMESA_MAX_WIDTH/HEIGHT need a current context; Mesa's limit is the GL maximum viewport
  // (16384 for llvmpipe), and OSMesaMakeCurrent refuses anything larger, which makeCurrent()
  // reports.
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace gesturelab::render

// GlContext's interface, the backend selection (createGlContext) and its report; the backends
// are gl_context_osmesa.cpp and gl_context_egl.cpp.
//
// GL dispatch with both backends in one binary (Mesa 22.3, Debian 12): libOSMesa exports every
// gl* entry point, and so do glvnd's libOpenGL/libGL. The render layer's gl* calls go through
// render/gl_api.h's table, filled from libOSMesa's exports (it links glvnd's libEGL only: no
// libOpenGL, no libGL), so every gl* call is libOSMesa's entry point, which dispatches through the
// per-thread table of Mesa's shared glapi (libglapi.so.0). Both OSMesa and the EGL vendor
// library libEGL_mesa (its DRI driver) link that same libglapi and set that table on
// make-current, so the calls reach whichever backend bound the thread last: the render tests
// check it with pixels, one backend and the other interleaved in one process. Linking
// libOpenGL first instead sends the calls through glvnd's libGLdispatch, which only EGL
// updates: OSMesa then draws nothing once an EGL context was bound and unbound. Filling the
// table per context through the backend's GetProcAddress would also serve a non-Mesa EGL vendor;
// createEglContext refuses such a vendor instead.
#include "render/gl_context.h"

#include <memory>
#include <string>
#include <string_view>

#include "render/error.h"
#include "render/gl_context_backend.h"

namespace gesturelab::render {

GlContext::~GlContext() = default;

namespace detail {

namespace {
thread_local const GlContext* tls_bound = nullptr;
}  // namespace

const GlContext* boundContext() { return tls_bound; }
void setBoundContext(const GlContext* context) { tls_bound = context; }

}  // namespace detail

std::string_view toString(GlBackend backend) {
  switch (backend) {
    case GlBackend::Auto:
      return "auto";
    case GlBackend::OsMesa:
      return "osmesa";
    case GlBackend::Egl:
      return "egl";
  }
  return "?";
}

GlBackend parseGlBackend(std::string_view name) {
  for (const GlBackend b : {GlBackend::Auto, GlBackend::OsMesa, GlBackend::Egl}) {
    if (name == toString(b)) return b;
  }
  throw RenderError("GL backend", "'" + std::string(name) + "' is not one of auto, osmesa, egl");
}

namespace {

// What Auto tries, in this order. OSMesa first: EGL picks a GPU driver wherever a render node
// exists, so with EGL first the default pixels (and MP4 bytes) would differ from machine to
// machine; OSMesa is llvmpipe everywhere.
constexpr GlBackend kAutoOrder[] = {GlBackend::OsMesa, GlBackend::Egl};

}  // namespace

std::unique_ptr<GlContext> createGlContext(GlBackend backend, int width, int height) {
  switch (backend) {
    case GlBackend::OsMesa:
      return createOsMesaContext(width, height);
    case GlBackend::Egl:
      return createEglContext(width, height);
    case GlBackend::Auto:
      break;
  }
  std::string errors;
  for (const GlBackend b : kAutoOrder) {
    try {
      return createGlContext(b, width, height);
    } catch (const RenderError& e) {
      errors += (errors.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw RenderError("GL backend auto", errors);
}

std::string glBackendReport() {
  std::string auto_pick = "none", lines;
  for (const GlBackend b : kAutoOrder) {
    lines += "\n  " + std::string(toString(b)) + ": ";
    try {
      lines += createGlContext(b, 2, 2)->description();
      if (auto_pick == "none") auto_pick = toString(b);
    } catch (const RenderError& e) {
      lines += "unavailable (" + std::string(e.what()) + ")";
    }
  }
  return "GL backend auto: " + auto_pick + lines;
}

}  // namespace gesturelab::render

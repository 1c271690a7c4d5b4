// An OpenGL context behind a small interface, so that backends (OSMesa, EGL surfaceless) can be
// swapped without touching the renderer. A context is current on one thread at a time: use it
// from one thread, or release() it there before another thread makes it current.
//
// GL entry points: the renderer calls gl* functions through render/gl_api.h, whose table holds
// libOSMesa's exports (loaded by both backends before their first GL call), which dispatch through
// Mesa's shared glapi (libglapi.so), whose per-thread dispatch table both OSMesa and Mesa's EGL
// driver set when they make a context current. So contexts of both backends work in one process, on
// one thread too, provided every make-current and unbind goes through these objects (gl_context.cpp
// says why). An EGL vendor other than Mesa does not use that dispatch table: createEglContext
// detects it and refuses.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace gesturelab::render {

class GlContext {
 public:
  virtual ~GlContext();
  // Makes this context current on the calling thread (a no-op when it already is). Throws
  // RenderError when the backend refuses.
  virtual void makeCurrent() = 0;
  // Unbinds this context from the calling thread if it is current there (else a no-op).
  virtual void release() = 0;
  // Backend, GL renderer and version, e.g. "OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL
  // 4.5 (Core Profile) Mesa 22.3.6" or "EGL (surfaceless): llvmpipe (LLVM 15.0.6, 256 bits),
  // OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  virtual std::string description() const = 0;

 protected:
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
};

// Which backend createGlContext uses. Auto: OSMesa, else EGL (see createGlContext).
enum class GlBackend { Auto, OsMesa, Egl };

// "auto", "osmesa", "egl".
std::string_view toString(GlBackend backend);
// The inverse of toString (exact, lower case). Throws RenderError (subject "GL backend") naming
// the value and the accepted ones.
GlBackend parseGlBackend(std::string_view name);

// An OSMesa core-profile context (OpenGL 3.3 or later) with an RGBA8 default framebuffer of
// width x height pixels (24-bit depth) in a buffer the context owns. The context is made current
// on the calling thread. Throws RenderError (subject "OSMesa") for a non-positive size, a size
// above OSMesa's maximum, or when Mesa cannot create a 3.3 core context.
std::unique_ptr<GlContext> createOsMesaContext(int width, int height);

// An EGL core-profile context (OpenGL 3.3 or later) on Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless): no default framebuffer at all, the caller draws into its own
// framebuffer objects; width x height is only checked (both >= 1), for symmetry with OSMesa. The
// context is made current on the calling thread. Throws RenderError (subject "EGL", with
// eglGetError's name where EGL gave one) for a non-positive size, no surfaceless platform, no 3.3
// core context, or an EGL vendor whose contexts the linked gl* entry points do not reach.
std::unique_ptr<GlContext> createEglContext(int width, int height);

// A context of `backend`. Auto prefers OSMesa and falls back to EGL when OSMesa fails: on
// llvmpipe both give the same pixels, but EGL would pick a GPU driver where a render node
// exists, whose pixels (and so the MP4 bytes) differ from machine to machine. Throws what the
// backend throws; Auto, when both fail, a RenderError (subject "GL backend auto") with both
// reasons.
std::unique_ptr<GlContext> createGlContext(GlBackend backend, int width, int height);

// What Auto picks and what each backend gives here, one line each, e.g.
//   GL backend auto: osmesa
//     osmesa: OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6
//     egl: EGL (surfaceless): llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) ...
// A backend that fails shows "unavailable (<its error>)". Creates (and destroys) a small context
// of each backend on the calling thread, which leaves no context current there.
std::string glBackendReport();

}  // namespace gesturelab::render

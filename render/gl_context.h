// An OpenGL context behind a small interface, so that backends (OSMesa now, EGL later) can be
// swapped without touching the renderer. A context is current on one thread at a time: use it
// from one thread, or release() it there before another thread makes it current.
#pragma once

#include <memory>
#include <string>

namespace gesturelab::render {

class GlContext {
 public:
  virtual ~GlContext();
  // Makes this context current on the calling thread (a no-op when it already is). Throws
  // RenderError when the backend refuses.
  virtual void makeCurrent() = 0;
  // Unbinds this context from the calling thread if it is current there (else a no-op).
  virtual void release() = 0;
  // Backend, GL renderer and version, e.g. "OSMesa 22.3.6: llvmpipe (LLVM 15.0.6, 256 bits),
  // OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  virtual std::string description() const = 0;

 protected:
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
};

// An OSMesa core-profile context (OpenGL 3.3 or later) with an RGBA8 default framebuffer of
// width x height pixels (24-bit depth) in a buffer the context owns. The context is made current
// on the calling thread. Throws RenderError for a non-positive size, a size above OSMesa's
// maximum, or when Mesa cannot create a 3.3 core context.
std::unique_ptr<GlContext> createOsMesaContext(int width, int height);

}  // namespace gesturelab::render

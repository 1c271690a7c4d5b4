// What the GlContext backends (gl_context_osmesa.cpp, gl_context_egl.cpp) share: the record of
// which of our contexts is bound on the calling thread, and a GL string helper.
//
// Why a record of our own: the gl* entry points dispatch through Mesa's shared glapi, whose
// per-thread current context is set by whichever backend made a context current last, while each
// backend's own query (OSMesaGetCurrentContext, eglGetCurrentContext) keeps reporting its own
// context after the other backend has taken the thread. So a backend may skip a make-current
// only when this record names its context, and every bind, unbind or destruction updates it.
#pragma once

#include <string>

#include "render/gl_api.h"
#include "render/gl_context.h"

namespace gesturelab::render::detail {

// The context whose make-current was the last bind on this thread, or nullptr when none is
// known to be bound (nothing bound yet, or a context was unbound or destroyed since: that may
// have reset the thread's dispatch, so the next makeCurrent() binds again).
const GlContext* boundContext();
void setBoundContext(const GlContext* context);

// glGetString(name) of the current context, "?" when GL gives none.
inline std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

}  // namespace gesturelab::render::detail

// The OpenGL entry points the render layer calls, as a table loaded at run time from libOSMesa
// (render/shared_library.h says why it is not linked). Include this instead of <GL/gl.h>: every
// gl* name below is a macro for its table entry, so calls read as plain GL. The table is filled
// by load(), which both context backends call before their first GL call (gl_context.h), so any
// code that has a context may call GL.
//
// Why libOSMesa's exports for both backends: they dispatch through Mesa's shared glapi, whose
// per-thread table OSMesa and Mesa's EGL driver both set on make-current (gl_context.cpp).
// A gl* function that is not listed here has no definition to link against: add it to the list.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1  // the prototypes give the entry points' types (decltype)
#endif
#include <GL/gl.h>
#include <GL/glext.h>

// X(name) for every entry point in the table.
#define GESTURELAB_GL_FUNCTIONS(X)    \
  X(glAttachShader)                   \
  X(glBindBuffer)                     \
  X(glBindFramebuffer)                \
  X(glBindRenderbuffer)               \
  X(glBindVertexArray)                \
  X(glBlitFramebuffer)                \
  X(glBufferData)                     \
  X(glCheckFramebufferStatus)         \
  X(glClear)                          \
  X(glClearColor)                     \
  X(glCompileShader)                  \
  X(glCreateProgram)                  \
  X(glCreateShader)                   \
  X(glCullFace)                       \
  X(glDeleteBuffers)                  \
  X(glDeleteFramebuffers)             \
  X(glDeleteProgram)                  \
  X(glDeleteRenderbuffers)            \
  X(glDeleteShader)                   \
  X(glDeleteVertexArrays)             \
  X(glDepthFunc)                      \
  X(glDetachShader)                   \
  X(glDisable)                        \
  X(glDrawElements)                   \
  X(glEnable)                         \
  X(glEnableVertexAttribArray)        \
  X(glFramebufferRenderbuffer)        \
  X(glFrontFace)                      \
  X(glGenBuffers)                     \
  X(glGenFramebuffers)                \
  X(glGenRenderbuffers)               \
  X(glGenVertexArrays)                \
  X(glGetError)                       \
  X(glGetFloatv)                      \
  X(glGetIntegerv)                    \
  X(glGetProgramInfoLog)              \
  X(glGetProgramiv)                   \
  X(glGetShaderInfoLog)               \
  X(glGetShaderiv)                    \
  X(glGetString)                      \
  X(glGetUniformLocation)             \
  X(glLinkProgram)                    \
  X(glPixelStorei)                    \
  X(glReadBuffer)                     \
  X(glReadPixels)                     \
  X(glRenderbufferStorage)            \
  X(glRenderbufferStorageMultisample) \
  X(glScissor)                        \
  X(glShaderSource)                   \
  X(glUniform1i)                      \
  X(glUniform3fv)                     \
  X(glUniformMatrix4fv)               \
  X(glUseProgram)                     \
  X(glVertexAttribIPointer)           \
  X(glVertexAttribPointer)            \
  X(glViewport)

namespace gesturelab::render::gl_api {

#define GESTURELAB_GL_DECLARE(name) extern decltype(&::name) name;
GESTURELAB_GL_FUNCTIONS(GESTURELAB_GL_DECLARE)
#undef GESTURELAB_GL_DECLARE

// Loads libOSMesa and fills the table, once per process (thread-safe; later calls return at
// once). Throws RenderError (subject "OSMesa") when the library or one of its functions cannot
// be loaded; the next call tries again.
void load();

// libOSMesa's own function `name` (OSMesaCreateContextAttribs, ...), from the library load()
// opens. Throws RenderError as load() does.
void* osmesaSymbol(const char* name);

}  // namespace gesturelab::render::gl_api

// gl_api.cpp defines the table under the real names.
#ifndef GESTURELAB_GL_API_IMPLEMENTATION
#define glAttachShader ::gesturelab::render::gl_api::glAttachShader
#define glBindBuffer ::gesturelab::render::gl_api::glBindBuffer
#define glBindFramebuffer ::gesturelab::render::gl_api::glBindFramebuffer
#define glBindRenderbuffer ::gesturelab::render::gl_api::glBindRenderbuffer
#define glBindVertexArray ::gesturelab::render::gl_api::glBindVertexArray
#define glBlitFramebuffer ::gesturelab::render::gl_api::glBlitFramebuffer
#define glBufferData ::gesturelab::render::gl_api::glBufferData
#define glCheckFramebufferStatus ::gesturelab::render::gl_api::glCheckFramebufferStatus
#define glClear ::gesturelab::render::gl_api::glClear
#define glClearColor ::gesturelab::render::gl_api::glClearColor
#define glCompileShader ::gesturelab::render::gl_api::glCompileShader
#define glCreateProgram ::gesturelab::render::gl_api::glCreateProgram
#define glCreateShader ::gesturelab::render::gl_api::glCreateShader
#define glCullFace ::gesturelab::render::gl_api::glCullFace
#define glDeleteBuffers ::gesturelab::render::gl_api::glDeleteBuffers
#define glDeleteFramebuffers ::gesturelab::render::gl_api::glDeleteFramebuffers
#define glDeleteProgram ::gesturelab::render::gl_api::glDeleteProgram
#define glDeleteRenderbuffers ::gesturelab::render::gl_api::glDeleteRenderbuffers
#define glDeleteShader ::gesturelab::render::gl_api::glDeleteShader
#define glDeleteVertexArrays ::gesturelab::render::gl_api::glDeleteVertexArrays
#define glDepthFunc ::gesturelab::render::gl_api::glDepthFunc
#define glDetachShader ::gesturelab::render::gl_api::glDetachShader
#define glDisable ::gesturelab::render::gl_api::glDisable
#define glDrawElements ::gesturelab::render::gl_api::glDrawElements
#define glEnable ::gesturelab::render::gl_api::glEnable
#define glEnableVertexAttribArray ::gesturelab::render::gl_api::glEnableVertexAttribArray
#define glFramebufferRenderbuffer ::gesturelab::render::gl_api::glFramebufferRenderbuffer
#define glFrontFace ::gesturelab::render::gl_api::glFrontFace
#define glGenBuffers ::gesturelab::render::gl_api::glGenBuffers
#define glGenFramebuffers ::gesturelab::render::gl_api::glGenFramebuffers
#define glGenRenderbuffers ::gesturelab::render::gl_api::glGenRenderbuffers
#define glGenVertexArrays ::gesturelab::render::gl_api::glGenVertexArrays
#define glGetError ::gesturelab::render::gl_api::glGetError
#define glGetFloatv ::gesturelab::render::gl_api::glGetFloatv
#define glGetIntegerv ::gesturelab::render::gl_api::glGetIntegerv
#define glGetProgramInfoLog ::gesturelab::render::gl_api::glGetProgramInfoLog
#define glGetProgramiv ::gesturelab::render::gl_api::glGetProgramiv
#define glGetShaderInfoLog ::gesturelab::render::gl_api::glGetShaderInfoLog
#define glGetShaderiv ::gesturelab::render::gl_api::glGetShaderiv
#define glGetString ::gesturelab::render::gl_api::glGetString
#define glGetUniformLocation ::gesturelab::render::gl_api::glGetUniformLocation
#define glLinkProgram ::gesturelab::render::gl_api::glLinkProgram
#define glPixelStorei ::gesturelab::render::gl_api::glPixelStorei
#define glReadBuffer ::gesturelab::render::gl_api::glReadBuffer
#define glReadPixels ::gesturelab::render::gl_api::glReadPixels
#define glRenderbufferStorage ::gesturelab::render::gl_api::glRenderbufferStorage
#define glRenderbufferStorageMultisample \
  ::gesturelab::render::gl_api::glRenderbufferStorageMultisample
#define glScissor ::gesturelab::render::gl_api::glScissor
#define glShaderSource ::gesturelab::render::gl_api::glShaderSource
#define glUniform1i ::gesturelab::render::gl_api::glUniform1i
#define glUniform3fv ::gesturelab::render::gl_api::glUniform3fv
#define glUniformMatrix4fv ::gesturelab::render::gl_api::glUniformMatrix4fv
#define glUseProgram ::gesturelab::render::gl_api::glUseProgram
#define glVertexAttribIPointer ::gesturelab::render::gl_api::glVertexAttribIPointer
#define glVertexAttribPointer ::gesturelab::render::gl_api::glVertexAttribPointer
#define glViewport ::gesturelab::render::gl_api::glViewport
#endif

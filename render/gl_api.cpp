#define GESTURELAB_GL_API_IMPLEMENTATION  // the real gl* names: the table is defined here
#include "render/gl_api.h"

#include <mutex>

#include "render/shared_library.h"

namespace gesturelab::render::gl_api {

#define GESTURELAB_GL_DEFINE(name) decltype(&::name) name = nullptr;
GESTURELAB_GL_FUNCTIONS(GESTURELAB_GL_DEFINE)
#undef GESTURELAB_GL_DEFINE

namespace {

// Opened at the first call that succeeds (a throwing initialisation is retried next time).
const detail::SharedLibrary& osmesa() {
  static const detail::SharedLibrary library(GESTURELAB_OSMESA_SONAME, "OSMesa");
  return library;
}

}  // namespace

void load() {
  static std::once_flag loaded;  // an exception leaves it unset, so a later call retries
  std::call_once(loaded, [] {
    const detail::SharedLibrary& lib = osmesa();
#define GESTURELAB_GL_LOAD(name) name = lib.function<decltype(&::name)>(#name);
    GESTURELAB_GL_FUNCTIONS(GESTURELAB_GL_LOAD)
#undef GESTURELAB_GL_LOAD
  });
}

void* osmesaSymbol(const char* name) { return osmesa().symbol(name); }

}  // namespace gesturelab::render::gl_api

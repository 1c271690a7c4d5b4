#define GESTURELAB_LIBAV_API_IMPLEMENTATION  // the real names: the table is defined here
#include "render/libav_api.h"

#include <mutex>

#include "render/shared_library.h"

namespace gesturelab::render::libav_api {

#define GESTURELAB_LIBAV_DEFINE(library, name) decltype(&::name) name = nullptr;
GESTURELAB_LIBAV_FUNCTIONS(GESTURELAB_LIBAV_DEFINE)
#undef GESTURELAB_LIBAV_DEFINE

void load() {
  static std::once_flag loaded;  // an exception leaves it unset, so a later call retries
  std::call_once(loaded, [] {
    // Opened once: a library that fails to open is retried with the next load().
    static const detail::SharedLibrary avutil(GESTURELAB_AVUTIL_SONAME, "libav");
    static const detail::SharedLibrary avcodec(GESTURELAB_AVCODEC_SONAME, "libav");
    static const detail::SharedLibrary avformat(GESTURELAB_AVFORMAT_SONAME, "libav");
    static const detail::SharedLibrary swresample(GESTURELAB_SWRESAMPLE_SONAME, "libav");
#define GESTURELAB_LIBAV_LOAD(library, name) name = library.function<decltype(&::name)>(#name);
    GESTURELAB_LIBAV_FUNCTIONS(GESTURELAB_LIBAV_LOAD)
#undef GESTURELAB_LIBAV_LOAD
  });
}

}  // namespace gesturelab::render::libav_api

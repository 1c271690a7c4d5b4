#include "render/shared_library.h"

#include <dlfcn.h>

#include <utility>

#include "render/error.h"

namespace gesturelab::render::detail {

SharedLibrary::SharedLibrary(std::string soname, std::string subject)
    : soname_(std::move(soname)), subject_(std::move(subject)) {
  // RTLD_NOW: a missing symbol fails here, not at some later call; RTLD_LOCAL: the library's
  // symbols serve only the lookups below, never another library's references.
  handle_ = dlopen(soname_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw RenderError(subject_, "cannot load " + soname_ + ": " + (why ? why : "unknown reason"));
  }
}

void* SharedLibrary::symbol(const char* name) const {
  dlerror();  // clears an earlier error: a symbol may legitimately be at address 0 only in theory
  void* address = dlsym(handle_, name);
  if (address == nullptr) {
    const char* why = dlerror();
    throw RenderError(subject_, soname_ + " has no symbol '" + name + "'" +
                                    (why ? std::string(" (") + why + ")" : std::string()));
  }
  return address;
}

}  // namespace gesturelab::render::detail

// A shared library opened at run time (dlopen), for the render layer's heavy dependencies: Mesa
// (libOSMesa, with the LLVM behind llvmpipe) and libav with its hundred-odd codec libraries.
// Linked, they cost every gesturelab process about 0.18 s of dynamic linking before main(),
// whatever the command; opened here, only a command that renders or encodes pays, and it pays on
// a thread of its own while the speech is synthesised (render/clip.h renderClip).
#pragma once

#include <string>

namespace gesturelab::render::detail {

class SharedLibrary {
 public:
  // Opens `soname` (e.g. "libOSMesa.so.8": the exact name the build linked against, so the
  // ABI is the one the headers describe). Throws RenderError (subject `subject`) with dlerror's
  // reason when it cannot be loaded. The library stays loaded until the process ends.
  SharedLibrary(std::string soname, std::string subject);

  // The address of `name` in the library (or in what it loads); throws RenderError naming the
  // symbol and the library when there is none.
  void* symbol(const char* name) const;

  // Looks up `name` and converts it to the function pointer type F (F = decltype(&fn)).
  template <typename F>
  F function(const char* name) const {
    return reinterpret_cast<F>(symbol(name));
  }

  const std::string& soname() const { return soname_; }

 private:
  std::string soname_, subject_;
  void* handle_;
};

}  // namespace gesturelab::render::detail

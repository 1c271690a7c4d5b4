// base/file_io.h for the render layer: renderFileIo() runs a call into base and turns its
// base::FileError into RenderError(path, message), the one place where render translates them.
// Included by render's sources only.
#pragma once

#include <utility>

#include "base/file_io.h"
#include "render/error.h"

namespace gesturelab::render {

// Returns io()'s result; a base::FileError becomes a RenderError whose subject is the file's
// path (the target's, for writes) and whose message is the FileError's message.
template <typename Io>
decltype(auto) renderFileIo(Io&& io) {
  try {
    return std::forward<Io>(io)();
  } catch (const base::FileError& e) {
    throw RenderError(e.path(), e.message());
  }
}

}  // namespace gesturelab::render

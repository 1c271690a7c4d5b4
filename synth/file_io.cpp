#include "synth/file_io.h"

#include "base/file_io.h"
#include "synth/error.h"

namespace gesturelab::synth {
namespace {

// Runs `io` (a call into base/file_io.h); a FileError becomes the SynthError at its path.
template <typename Io>
decltype(auto) translated(Io&& io, std::string_view what = {}) {
  try {
    return io();
  } catch (const base::FileError& e) {
    throw SynthError(SourceLocation{e.path(), 0, 0},
                     what.empty() ? e.message() : std::string(what) + ": " + e.message());
  }
}

}  // namespace

std::string readFile(const std::string& path, std::string_view what) {
  return translated([&] { return base::readFile(path); }, what);
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  translated([&] { base::writeFileAtomic(path, content); });
}

}  // namespace gesturelab::synth

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "synth/error.h"
#include "synth/export.h"

namespace gesturelab::synth {

void writeFileAtomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  // The temporary lives beside the target so that rename() stays on one file system.
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw SynthError(SourceLocation{path, 0, 0}, "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw SynthError(SourceLocation{path, 0, 0}, "write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw SynthError(SourceLocation{path, 0, 0}, "cannot rename temporary file into place");
  }
}

void writeAnimation(const Animation& anim, const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return writeAnimationJson(anim, path);
  if (ext == ".bvh") return writeBvh(anim, path);
  if (ext == ".bap") return writeBap(anim, path);
  throw SynthError(SourceLocation{path, 0, 0},
                   "unknown output format '" + ext + "' (expected .json, .bvh or .bap)");
}

}  // namespace gesturelab::synth

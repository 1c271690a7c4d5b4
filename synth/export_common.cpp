#include <filesystem>

#include "synth/error.h"
#include "synth/export.h"

namespace gesturelab::synth {

void writeAnimation(const Animation& anim, const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return writeAnimationJson(anim, path);
  if (ext == ".bvh") return writeBvh(anim, path);
  if (ext == ".bap") return writeBap(anim, path);
  throw SynthError(SourceLocation{path, 0, 0},
                   "unknown output format '" + ext + "' (expected .json, .bvh or .bap)");
}

}  // namespace gesturelab::synth

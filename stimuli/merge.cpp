// `stimuli check` and `stimuli merge` (docs/formats.md "Stimulus builder", shards).
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "base/file_io.h"
#include "stimuli/build.h"
#include "stimuli/error.h"
#include "stimuli/manifest.h"
#include "stimuli/preview.h"
#include "stimuli/sha256.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;

// A manifest path must stay inside the set folder: relative, '/'-separated, no "..".
bool safePath(const std::string& p) {
  if (p.empty() || p.front() == '/' || p.find('\\') != std::string::npos) return false;
  for (const auto& part : fs::path(p)) {
    if (part == ".." || part == ".") return false;
  }
  return true;
}

void checkFile(const std::string& dir, const std::string& what, const std::string& path,
               const std::string& sha, std::vector<std::string>& problems) {
  if (!safePath(path)) {
    problems.push_back(what + ": path '" + path + "' is not a relative path inside the set");
    return;
  }
  const std::string full = (fs::path(dir) / path).string();
  std::error_code ec;
  if (!fs::is_regular_file(full, ec)) {
    problems.push_back(path + ": missing (" + what + ")");
    return;
  }
  if (sha256File(full) != sha)
    problems.push_back(path + ": SHA-256 differs from the manifest (" + what + ")");
}

template <typename T>
std::string entryText(const T& e) {
  Manifest m;
  if constexpr (std::is_same_v<T, ManifestClip>) m.clips.push_back(e);
  if constexpr (std::is_same_v<T, ManifestComposite>) m.composites.push_back(e);
  if constexpr (std::is_same_v<T, ManifestPair>) m.pairs.push_back(e);
  if constexpr (std::is_same_v<T, ManifestRanking>) m.rankings.push_back(e);
  return manifestJson(m);
}

template <typename T>
void mergeInto(std::map<std::string, T>& into, const std::vector<T>& from, const std::string& dir,
               const char* what) {
  for (const T& e : from) {
    auto [it, fresh] = into.emplace(e.id, e);
    if (!fresh && entryText(it->second) != entryText(e)) {
      throw StimuliError(
          dir, std::string(what) + " '" + e.id + "' conflicts with the same id in another shard");
    }
  }
}

template <typename T>
std::vector<T> values(const std::map<std::string, T>& m) {
  std::vector<T> out;
  for (const auto& [id, e] : m) out.push_back(e);
  return out;
}

}  // namespace

std::vector<std::string> checkSet(const std::string& dir) {
  const Manifest m = readManifest((fs::path(dir) / kManifestName).string());
  std::vector<std::string> problems;
  std::set<std::string> ids;
  for (const ManifestClip& c : m.clips) {
    if (!ids.insert(c.id).second) problems.push_back("clip " + c.id + ": duplicate id");
    checkFile(dir, "clip " + c.id, c.path, c.sha256, problems);
    if (!c.still.empty())
      checkFile(dir, "still of clip " + c.id, c.still, c.still_sha256, problems);
  }
  for (const ManifestComposite& c : m.composites) {
    if (!ids.insert(c.id).second) problems.push_back("composite " + c.id + ": duplicate id");
    checkFile(dir, "composite " + c.id, c.path, c.sha256, problems);
    for (const std::string& member : c.members) {
      if (std::none_of(m.clips.begin(), m.clips.end(),
                       [&](const ManifestClip& k) { return k.id == member; }))
        problems.push_back("composite " + c.id + ": member '" + member +
                           "' is not a clip of the set");
    }
  }
  // A file shared by two ids is checked once per id: fine, and rare.
  std::sort(problems.begin(), problems.end());
  problems.erase(std::unique(problems.begin(), problems.end()), problems.end());
  return problems;
}

void mergeSets(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw StimuliError("stimuli merge", "no shard folders given");
  std::vector<Manifest> manifests;
  for (const std::string& d : dirs) {
    const std::vector<std::string> problems = checkSet(d);
    if (!problems.empty()) {
      throw StimuliError(d, "fails its check (" + std::to_string(problems.size()) +
                                " problem(s)), first: " + problems.front());
    }
    manifests.push_back(readManifest((fs::path(d) / kManifestName).string()));
  }
  const Manifest& first = manifests.front();
  int count = 0;
  std::set<int> seen;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    const Manifest& m = manifests[i];
    if (m.set != first.set || m.set_hash != first.set_hash) {
      throw StimuliError(dirs[i], "is a build of another set (or of other settings) than " +
                                      dirs.front() + " (set '" + m.set + "' vs '" + first.set +
                                      "', set_hash differs)");
    }
    if (m.program != first.program) {
      throw StimuliError(
          dirs[i], "was built by " + m.program + ", " + dirs.front() + " by " + first.program);
    }
    if (m.min_difference_px != first.min_difference_px)
      throw StimuliError(dirs[i], "was built with another --min-difference than " + dirs.front());
    const Shard s = m.shard ? parseShard(*m.shard) : Shard{};
    if (i == 0) count = s.count;
    if (s.count != count) {
      throw StimuliError(dirs[i], "is shard " + std::to_string(s.index) + "/" +
                                      std::to_string(s.count) + ", the others are of " +
                                      std::to_string(count));
    }
    if (!seen.insert(s.index).second)
      throw StimuliError(dirs[i], "shard " + std::to_string(s.index) + " is given twice");
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int k = 1; k <= count; ++k)
      if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    throw StimuliError("stimuli merge",
                       "shard(s) " + missing + " of " + std::to_string(count) + " are missing");
  }
  std::map<std::string, ManifestClip> clips;
  std::map<std::string, ManifestComposite> composites;
  std::map<std::string, ManifestPair> pairs;
  std::map<std::string, ManifestRanking> rankings;
  std::map<std::string, std::string> file_source;  // path -> shard folder holding it
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    mergeInto(clips, manifests[i].clips, dirs[i], "clip");
    mergeInto(composites, manifests[i].composites, dirs[i], "composite");
    mergeInto(pairs, manifests[i].pairs, dirs[i], "pair");
    mergeInto(rankings, manifests[i].rankings, dirs[i], "ranking");
    for (const ManifestClip& c : manifests[i].clips) {
      file_source.emplace(c.path, dirs[i]);
      if (!c.still.empty()) file_source.emplace(c.still, dirs[i]);
    }
    for (const ManifestComposite& c : manifests[i].composites) file_source.emplace(c.path, dirs[i]);
  }
  Manifest out;
  out.set = first.set;
  out.program = first.program;
  out.set_hash = first.set_hash;
  out.min_difference_px = first.min_difference_px;
  out.video = first.video;
  out.clips = values(clips);
  out.composites = values(composites);
  out.pairs = values(pairs);
  out.rankings = values(rankings);

  // Files first, the manifest last (a folder with a manifest is complete).
  for (const auto& [path, src] : file_source) {
    const fs::path target = fs::path(out_dir) / path;
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw StimuliError(target.parent_path().string(), "cannot create: " + ec.message());
    try {
      const std::string bytes = base::readFile((fs::path(src) / path).string());
      if (fs::exists(target, ec) && base::readFile(target.string()) == bytes) continue;
      base::writeFileAtomic(target.string(), bytes);
    } catch (const base::FileError& e) {
      throw StimuliError(e.path(), e.message());
    }
  }
  try {
    const std::string preview = previewHtml(out);
    const std::string manifest = manifestJson(out);
    base::writeFileAtomic((fs::path(out_dir) / kPreviewName).string(), preview);
    base::writeFileAtomic((fs::path(out_dir) / kManifestName).string(), manifest);
  } catch (const base::FileError& e) {
    throw StimuliError(e.path(), e.message());
  }
}

}  // namespace gesturelab::stimuli

#include "study/manifest.h"

#include <filesystem>

#include "stimuli/error.h"
#include "stimuli/manifest.h"
#include "study/error.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

// The value sets of formats.md section 14.
bool oneOf(const std::string& v, std::initializer_list<const char*> set) {
  for (const char* s : set)
    if (v == s) return true;
  return false;
}

bool validId(const std::string& id) {
  if (id.empty()) return false;
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool validSha256(const std::string& s) {
  if (s.size() != 64) return false;
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

// The runner's checks of one entry beyond the manifest's syntax (which stimuli::parseManifest
// checks): every error names the manifest and the field (`clips[3].path`).
struct Checker {
  const StimulusSet& set;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw StudyError(set.manifest, field + ": " + what);
  }
  std::optional<std::string> valueOf(const std::optional<std::string>& v, const std::string& field,
                                     std::initializer_list<const char*> values) const {
    if (v && !oneOf(*v, values)) fail(field, "'" + *v + "' is not allowed");
    return v;
  }
  // The path: relative, '/'-separated, no '..', a regular file inside the set once resolved.
  std::string resolve(const std::string& path, const std::string& where) const {
    std::error_code ec;
    const fs::path p(path);
    if (path.empty() || p.is_absolute()) fail(where + ".path", "not a relative path");
    for (const fs::path& part : p)
      if (part == "..") fail(where + ".path", "'" + path + "' contains '..'");
    const fs::path full = fs::path(set.dir) / p;
    if (!fs::is_regular_file(full, ec))
      fail(where + ".path", "'" + full.string() + "' does not exist or is not a file");
    const std::string resolved = fs::canonical(full, ec).string();
    if (ec || resolved.rfind(set.dir + "/", 0) != 0)
      fail(where + ".path", "'" + path + "' resolves outside the set directory");
    return resolved;
  }
  void common(SetEntry& e, const std::string& where) const {
    if (!validId(e.id)) fail(where + ".id", "'" + e.id + "' has characters outside [A-Za-z0-9_.-]");
    if (!validSha256(e.sha256)) fail(where + ".sha256", "not 64 lower-case hex digits");
    if (!(e.duration > 0)) fail(where + ".duration", "not positive");
    e.resolved = resolve(e.path, where);
  }
};

}  // namespace

StimulusSet loadStimulusSet(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw StudyError(dir, "not a stimulus set directory");
  StimulusSet set;
  set.dir = fs::canonical(dir, ec).string();
  if (ec) throw StudyError(dir, "cannot resolve: " + ec.message());
  set.manifest = (fs::path(set.dir) / kManifestFile).string();
  if (!fs::is_regular_file(set.manifest, ec))
    throw StudyError(set.manifest, "cannot read (not a built stimulus set?)");
  // The manifest's syntax and types: stimuli's reader (the one that writes it), its messages.
  stimuli::Manifest m;
  try {
    m = stimuli::readManifest(set.manifest);
  } catch (const stimuli::StimuliError& e) {
    throw StudyError(set.manifest, e.message());
  } catch (const std::exception& e) {
    throw StudyError(set.manifest, e.what());
  }
  const Checker c{set};
  const auto add = [&](SetEntry e, const std::string& where) {
    if (set.by_id.count(e.id) != 0) c.fail(where + ".id", "'" + e.id + "' is listed twice");
    set.by_id[e.id] = set.entries.size();
    set.by_sha256.emplace(e.sha256, set.entries.size());
    set.entries.push_back(std::move(e));
  };
  for (std::size_t i = 0; i < m.clips.size(); ++i) {
    const stimuli::ManifestClip& mc = m.clips[i];
    const std::string where = "clips[" + std::to_string(i) + "]";
    SetEntry e;
    e.id = mc.id;
    e.path = mc.path;
    e.sha256 = mc.sha256;
    e.duration = mc.duration;
    c.common(e, where);
    e.utterance = mc.utterance;
    e.model = std::string(synth::toString(mc.model));
    e.role = mc.role;
    if (!oneOf(mc.role, {"neutral", "modified", "strong", "slight", "inconsistent"}))
      c.fail(where + ".role", "'" + mc.role + "' is not a role of section 14");
    e.dimension =
        c.valueOf(mc.dimension, where + ".dimension", {"oac", "spc", "tmp", "flt", "pwr", "rep"});
    e.direction = c.valueOf(mc.direction, where + ".direction", {"increase", "decrease"});
    e.intent = c.valueOf(mc.intent, where + ".intent", {"abrupt", "vigorous", "sluggish"});
    if (mc.role == "modified" && (!e.dimension || !e.direction))
      c.fail(where, "a modified clip needs a dimension and a direction");
    if ((mc.role == "strong" || mc.role == "slight" || mc.role == "inconsistent") && !e.intent)
      c.fail(where + ".intent", "a " + mc.role + " clip needs an intent");
    add(std::move(e), where);
  }
  for (std::size_t i = 0; i < m.composites.size(); ++i) {
    const stimuli::ManifestComposite& mc = m.composites[i];
    const std::string where = "composites[" + std::to_string(i) + "]";
    SetEntry e;
    e.composite = true;
    e.id = mc.id;
    e.path = mc.path;
    e.sha256 = mc.sha256;
    e.duration = mc.duration;
    c.common(e, where);
    e.composite_kind = mc.kind;
    e.model = std::string(synth::toString(mc.model));
    if (!oneOf(mc.kind, {"paired", "ranked"}))
      c.fail(where + ".kind", "'" + mc.kind + "' is neither paired nor ranked");
    e.members = mc.members;
    add(std::move(e), where);
  }
  for (const SetEntry& e : set.entries)
    for (const std::string& mem : e.members) {
      const auto it = set.by_id.find(mem);
      if (it == set.by_id.end() || set.entries[it->second].composite)
        c.fail("composites '" + e.id + "'.members", "'" + mem + "' is not a clip of the set");
      if (set.entries[it->second].model != e.model)
        c.fail("composites '" + e.id + "'.model", "'" + e.model + "', but its member '" + mem +
                                                      "' is " + set.entries[it->second].model +
                                                      "'s");
    }
  return set;
}

StimulusRow stimulusRow(const SetEntry& e) {
  StimulusRow r;
  r.id = e.id;
  r.kind = e.composite ? "composite" : "clip";
  r.utterance = e.utterance;
  r.role = e.role;
  r.dimension = e.dimension;
  r.direction = e.direction;
  r.intent = e.intent;
  r.members = e.members;
  r.model = e.model;
  return r;
}

}  // namespace gesturelab::study

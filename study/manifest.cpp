#include "study/manifest.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "study/error.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

// A field reader that names the manifest and the field in every error.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw StudyError(file, field + ": " + what);
  }
  std::string string(const json& o, const std::string& where, const char* key) const {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_string()) fail(where + "." + key, "missing or not a string");
    return it->get<std::string>();
  }
  std::optional<std::string> optString(const json& o, const std::string& where, const char* key,
                                       std::initializer_list<const char*> values) const {
    const auto it = o.find(key);
    if (it == o.end() || it->is_null()) return std::nullopt;
    if (!it->is_string()) fail(where + "." + key, "not a string or null");
    const std::string v = it->get<std::string>();
    if (values.size() > 0 && !oneOf(v, values))
      fail(where + "." + key, "'" + v + "' is not allowed");
    return v;
  }
  double number(const json& o, const std::string& where, const char* key) const {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_number()) fail(where + "." + key, "missing or not a number");
    return it->get<double>();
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
  std::ifstream in(set.manifest, std::ios::binary);
  if (!in) throw StudyError(set.manifest, "cannot read (not a built stimulus set?)");
  std::stringstream text;
  text << in.rdbuf();
  json root;
  try {
    root = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw StudyError(set.manifest, std::string("malformed JSON: ") + e.what());
  }
  const Reader r{set.manifest};
  if (!root.is_object()) r.fail("(top level)", "not an object");
  if (!root.contains("version") || !root["version"].is_number_integer() ||
      root["version"].get<int>() != kManifestVersion)
    r.fail("version", "missing or not " + std::to_string(kManifestVersion));
  for (const char* list : {"clips", "composites"}) {
    if (!root.contains(list) || !root[list].is_array()) r.fail(list, "missing or not an array");
    const bool composite = std::string(list) == "composites";
    for (std::size_t i = 0; i < root[list].size(); ++i) {
      const json& o = root[list][i];
      const std::string where = std::string(list) + "[" + std::to_string(i) + "]";
      if (!o.is_object()) r.fail(where, "not an object");
      SetEntry e;
      e.composite = composite;
      e.id = r.string(o, where, "id");
      if (!validId(e.id))
        r.fail(where + ".id", "'" + e.id + "' has characters outside [A-Za-z0-9_.-]");
      e.path = r.string(o, where, "path");
      e.sha256 = r.string(o, where, "sha256");
      if (!validSha256(e.sha256)) r.fail(where + ".sha256", "not 64 lower-case hex digits");
      e.duration = r.number(o, where, "duration");
      if (!(e.duration > 0)) r.fail(where + ".duration", "not positive");
      if (composite) {
        e.composite_kind = r.string(o, where, "kind");
        if (!oneOf(e.composite_kind, {"paired", "ranked"}))
          r.fail(where + ".kind", "'" + e.composite_kind + "' is neither paired nor ranked");
        if (!o.contains("members") || !o["members"].is_array())
          r.fail(where + ".members", "missing or not an array");
        for (const json& m : o["members"]) {
          if (!m.is_string()) r.fail(where + ".members", "not an array of strings");
          e.members.push_back(m.get<std::string>());
        }
      } else {
        e.utterance = r.string(o, where, "utterance");
        e.role = r.string(o, where, "role");
        if (!oneOf(*e.role, {"neutral", "modified", "strong", "slight", "inconsistent"}))
          r.fail(where + ".role", "'" + *e.role + "' is not a role of section 14");
        e.dimension =
            r.optString(o, where, "dimension", {"oac", "spc", "tmp", "flt", "pwr", "rep"});
        e.direction = r.optString(o, where, "direction", {"increase", "decrease"});
        e.intent = r.optString(o, where, "intent", {"abrupt", "vigorous", "sluggish"});
        if (*e.role == "modified" && (!e.dimension || !e.direction))
          r.fail(where, "a modified clip needs a dimension and a direction");
        if ((*e.role == "strong" || *e.role == "slight" || *e.role == "inconsistent") && !e.intent)
          r.fail(where + ".intent", "a " + *e.role + " clip needs an intent");
      }
      // The path: relative, '/'-separated, no '..', and inside the set once resolved.
      const fs::path p(e.path);
      if (e.path.empty() || p.is_absolute()) r.fail(where + ".path", "not a relative path");
      for (const fs::path& part : p)
        if (part == "..") r.fail(where + ".path", "'" + e.path + "' contains '..'");
      const fs::path full = fs::path(set.dir) / p;
      if (!fs::is_regular_file(full, ec))
        r.fail(where + ".path", "'" + full.string() + "' does not exist or is not a file");
      const std::string resolved = fs::canonical(full, ec).string();
      if (ec || resolved.rfind(set.dir + "/", 0) != 0)
        r.fail(where + ".path", "'" + e.path + "' resolves outside the set directory");
      e.resolved = resolved;
      if (set.by_id.count(e.id) != 0) r.fail(where + ".id", "'" + e.id + "' is listed twice");
      set.by_id[e.id] = set.entries.size();
      set.by_sha256.emplace(e.sha256, set.entries.size());
      set.entries.push_back(std::move(e));
    }
  }
  for (const SetEntry& e : set.entries)
    for (const std::string& m : e.members) {
      const auto it = set.by_id.find(m);
      if (it == set.by_id.end() || set.entries[it->second].composite)
        r.fail("composites '" + e.id + "'.members", "'" + m + "' is not a clip of the set");
    }
  return set;
}

}  // namespace gesturelab::study

// A small stimulus set written for a test: a manifest (formats.md section 14) over files of
// deterministic bytes. The study runner never decodes the videos, so the API tests need only the
// files' sizes and bytes (Range); the browser test makes real MP4s itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/server.h"

namespace gesturelab::testing {

struct SetSpec {
  std::vector<std::string> utterances = {"u1", "u2"};
  std::vector<std::string> dimensions = {"spc", "tmp", "pwr"};
  std::vector<std::string> intents = {"abrupt", "sluggish"};
  std::size_t file_bytes = 50000;
  // Expressivity models: empty, one set of clips without "model" (a manifest written before the
  // field); else the clips once per model, ids MODEL-..., "model" recorded.
  std::vector<std::string> models = {};
};

// The design of the built-in paper set (stimuli/sets/paper.xml): its three utterances, every
// dimension in both directions, the three intents; small files (only the manifest matters to a
// simulation).
inline SetSpec paperDesignSpec() {
  SetSpec s;
  s.utterances = {"gurley_brown", "weekend", "small_box"};
  s.dimensions = {"oac", "spc", "tmp", "flt", "pwr", "rep"};
  s.intents = {"abrupt", "vigorous", "sluggish"};
  s.file_bytes = 64;
  return s;
}

// The bytes of clip `id`: a fixed function of the id and the offset.
inline std::string clipBytes(const std::string& id, std::size_t n) {
  std::string out(n, '\0');
  std::uint32_t h = 2166136261u;
  for (const char c : id) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  for (std::size_t i = 0; i < n; ++i) {
    h = h * 1664525u + 1013904223u;
    out[i] = static_cast<char>(h >> 24);
  }
  return out;
}

// Writes DIR/clips/*.mp4 and DIR/manifest.json; returns the manifest as written.
inline nlohmann::json writeSet(const std::filesystem::path& dir, const SetSpec& spec = {}) {
  std::filesystem::create_directories(dir / "clips");
  nlohmann::json clips = nlohmann::json::array();
  std::string model;  // of the clips being added ("": none recorded)
  const auto add = [&](const std::string& plain_id, const std::string& utt, const std::string& role,
                       const nlohmann::json& dim, const nlohmann::json& dir_,
                       const nlohmann::json& intent) {
    const std::string id = model.empty() ? plain_id : model + "-" + plain_id;
    const std::string rel = "clips/" + id + ".mp4";
    const std::string bytes = clipBytes(id, spec.file_bytes);
    std::ofstream(dir / rel, std::ios::binary) << bytes;
    nlohmann::json clip{
        {"id", id},
        {"path", rel},
        {"sha256", study::sha256Hex(bytes)},
        {"duration", 2.0},
        {"utterance", utt},
        {"expressivity",
         {{"oac", 0.5}, {"spc", 0}, {"tmp", 0}, {"flt", 0}, {"pwr", 0}, {"rep", 0}}},
        {"role", role},
        {"dimension", dim},
        {"direction", dir_},
        {"intent", intent}};
    if (!model.empty()) clip["model"] = model;
    clips.push_back(clip);
  };
  std::vector<std::string> models = spec.models;
  if (models.empty()) models.push_back("");
  for (const std::string& m : models) {
    model = m;
    for (const std::string& u : spec.utterances) {
      add(u + "-neutral", u, "neutral", nullptr, nullptr, nullptr);
      for (const std::string& d : spec.dimensions)
        for (const char* dir_ : {"increase", "decrease"})
          add(u + "-" + d + "-" + dir_, u, "modified", d, dir_, nullptr);
      for (const std::string& i : spec.intents)
        for (const char* role : {"strong", "slight", "inconsistent"})
          add(u + "-" + i + "-" + role, u, role, nullptr, nullptr, i);
    }
  }
  nlohmann::json m{{"version", 1}, {"clips", clips}, {"composites", nlohmann::json::array()}};
  std::ofstream(dir / "manifest.json") << m.dump(2);
  return m;
}

}  // namespace gesturelab::testing

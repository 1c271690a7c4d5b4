// The study runner's reading of a built stimulus set: its manifest.json (docs/formats.md section
// 14, "Stimulus set: manifest.json", a contract), parsed by stimuli's own reader
// (stimuli/manifest.h readManifest, which checks the syntax and the fields' types), and the files
// it lists. A set is accepted only whole: on top of the reader's checks, ids are valid and
// unique, hashes are 64 hex digits, durations positive, roles, dimensions, directions and intents
// of section 14's sets, and every path is relative, free of `..`, and names a regular file that
// lies inside the set directory after symlinks are resolved.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "study/store.h"

namespace gesturelab::study {

// The manifest version the runner reads.
inline constexpr int kManifestVersion = 1;
inline constexpr const char* kManifestFile = "manifest.json";

struct SetEntry {
  std::string id;
  std::string path;      // as in the manifest, relative to the set directory
  std::string resolved;  // absolute, symlinks resolved, inside the set directory
  std::string sha256;    // 64 lower-case hex digits
  double duration = 0;   // s
  bool composite = false;
  // The expressivity model the clip (a composite: its members) was made with: paper2005 or
  // gesturelab (a manifest without "model": gesturelab). Never sent to a participant.
  std::string model;
  // Clips: the manifest's fields.
  std::optional<std::string> utterance, role, dimension, direction, intent;
  // Composites: paired | ranked, and the member clip ids in order.
  std::string composite_kind;
  std::vector<std::string> members;
};

struct StimulusSet {
  std::string dir;                               // absolute, symlinks resolved
  std::string manifest;                          // the manifest's path
  std::vector<SetEntry> entries;                 // clips, then composites, in manifest order
  std::map<std::string, std::size_t> by_id;      // id -> index in entries
  std::map<std::string, std::size_t> by_sha256;  // file hash -> index (the media URLs)

  const SetEntry& entry(const std::string& id) const { return entries.at(by_id.at(id)); }
};

// Reads DIR/manifest.json and checks every listed file. Throws StudyError naming the manifest
// and the field (`clips[3].path`) or the file that is missing or outside the set.
StimulusSet loadStimulusSet(const std::string& dir);

// An entry as the study database's `stimuli` table records it (study/store.h), the server's and
// the simulation's rows alike.
StimulusRow stimulusRow(const SetEntry& e);

}  // namespace gesturelab::study

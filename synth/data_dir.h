// The built-in data (gesture lexicon, expressivity presets, agent profiles, example utterances)
// as one directory with a fixed layout, the installed one:
//   ROOT/lexicon/            *.gesture prototypes + functions.xml (source: synth/data/lexicon)
//   ROOT/presets.xml         expressivity presets               (source: synth/data/presets.xml)
//   ROOT/agents/default.xml  the shipped agent profile         (source: stimuli/data/agents)
//   ROOT/utterances/*.apml   example utterances                (source: stimuli/data/utterances)
// An install puts ROOT at PREFIX/share/gesturelab; the build tree stages the same layout at
// BUILD/share/gesturelab (symbolic links into the source tree, made by CMake). The synthesis
// library never looks for ROOT itself and reads no environment: the caller (the command line,
// a test) decides where it is and constructs a DataDir.
#pragma once

#include <string>
#include <vector>

namespace gesturelab::synth {

class DataDir {
 public:
  // root: the data directory (may be relative; kept as given, no trailing '/' needed).
  explicit DataDir(std::string root);

  const std::string& root() const { return root_; }
  std::string lexiconDir() const { return path("lexicon"); }
  std::string presetFile() const { return path("presets.xml"); }
  std::string agentFile() const { return path("agents/default.xml"); }
  std::string utterancesDir() const { return path("utterances"); }
  // The example utterance NAME (without ".apml"), e.g. utterance("fig2").
  std::string utterance(const std::string& name) const {
    return path("utterances/" + name + ".apml");
  }
  // ROOT/relative.
  std::string path(const std::string& relative) const;

  // The entries a usable data directory must have (lexicon/, presets.xml, agents/default.xml)
  // that are missing under root, as relative names; empty when the directory is complete.
  std::vector<std::string> missing() const;

 private:
  std::string root_;
};

}  // namespace gesturelab::synth

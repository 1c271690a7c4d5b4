// What the stimulus suites share: the built-in data, a set loaded and expanded, and set file
// texts for the format's cases.
#pragma once

#include <string>

#include "stimuli/expand.h"
#include "stimuli/set.h"
#include "tests/test_data.h"

namespace gesturelab::stimuli {

inline const std::string kVersion = "gesturelab test";

inline std::string dataRoot() { return test_data::dataDir().root(); }

struct Loaded {
  StimulusSet set;
  Inputs inputs;
  Expansion x;
};

inline Loaded load(const std::string& path) {
  Loaded l;
  l.set = loadStimulusSet(path);
  l.inputs = loadInputs(l.set, dataRoot(), kVersion);
  l.x = expandSet(l.set, l.inputs);
  return l;
}

inline Loaded builtin(const std::string& name) {
  return load(dataRoot() + "/sets/" + name + ".xml");
}

// A set file text with the usual header and `body` inside <stimulus-set>.
inline std::string setText(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<stimulus-set name=\"t\">\n"
         "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
         body + "</stimulus-set>\n";
}

inline const std::string kSingle =
    "  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\" decrease=\"-1\"/>\n"
    "  </single-parameter>\n";

}  // namespace gesturelab::stimuli

// Where the tests find the built-in data: the build tree's staged data directory
// (BUILD/share/gesturelab, the installed layout of synth/data_dir.h), given to each test target
// as GESTURELAB_TEST_DATA by tests/CMakeLists.txt; and the source tree (GESTURELAB_SOURCE_DIR),
// for the documents the tests check against the code. Nothing here reads the environment.
#pragma once

#include <string>

#include "synth/data_dir.h"

namespace gesturelab::test_data {

inline const synth::DataDir& dataDir() {
  static const synth::DataDir dir(GESTURELAB_TEST_DATA);
  return dir;
}

// SOURCE_DIR/relative, e.g. sourcePath("docs/gesture-language.md").
inline std::string sourcePath(const std::string& relative) {
  return std::string(GESTURELAB_SOURCE_DIR) + "/" + relative;
}

}  // namespace gesturelab::test_data

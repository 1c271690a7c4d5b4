#include "synth/data_dir.h"

#include <filesystem>
#include <system_error>
#include <utility>

namespace gesturelab::synth {

namespace fs = std::filesystem;

DataDir::DataDir(std::string root) : root_(std::move(root)) {
  while (root_.size() > 1 && root_.back() == '/') root_.pop_back();
}

std::string DataDir::path(const std::string& relative) const {
  return root_.empty() ? relative : root_ + "/" + relative;
}

std::vector<std::string> DataDir::missing() const {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(lexiconDir(), ec)) out.push_back("lexicon/");
  if (!fs::is_regular_file(presetFile(), ec)) out.push_back("presets.xml");
  if (!fs::is_regular_file(agentFile(), ec)) out.push_back("agents/default.xml");
  return out;
}

}  // namespace gesturelab::synth

// The command line's data directory lookup (cli/data_lookup.h): --data, then $GESTURELAB_DATA,
// then next to the executable (install layout, then build-tree layout); an incomplete directory
// that was named explicitly is an error naming it and its source, never skipped.
#include "cli/data_lookup.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "synth/error.h"
#include "tests/test_data.h"

namespace fs = std::filesystem;
using gesturelab::cli::DataLookup;
using gesturelab::cli::DataSource;
using gesturelab::cli::findDataDir;
using gesturelab::synth::DataDir;
using gesturelab::synth::SynthError;

namespace {

class DataLookupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gesturelab_lookup_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A complete data directory at root_/relative (empty files are enough for the lookup).
  std::string makeData(const std::string& relative) {
    const fs::path dir = root_ / relative;
    fs::create_directories(dir / "lexicon");
    fs::create_directories(dir / "agents");
    std::ofstream(dir / "presets.xml") << "<presets/>\n";
    std::ofstream(dir / "agents/default.xml") << "<agent/>\n";
    return dir.string();
  }
  std::string path(const std::string& relative) const { return (root_ / relative).string(); }

  // The message of the SynthError that findDataDir throws (fails the test when none).
  static std::string errorOf(const DataLookup& lookup) {
    try {
      findDataDir(lookup);
    } catch (const SynthError& e) {
      return e.what();
    }
    ADD_FAILURE() << "findDataDir did not throw";
    return "";
  }

  fs::path root_;
};

TEST_F(DataLookupTest, OptionWinsOverEnvironmentAndExecutable) {
  DataLookup lookup;
  lookup.option = makeData("opt");
  lookup.environment = makeData("env");
  makeData("prefix/share/gesturelab");
  lookup.executable = path("prefix/bin/gesturelab");
  const auto found = findDataDir(lookup);
  EXPECT_EQ(found.dir.root(), path("opt"));
  EXPECT_EQ(found.source, DataSource::kOption);
}

TEST_F(DataLookupTest, EnvironmentWinsOverExecutable) {
  DataLookup lookup;
  lookup.environment = makeData("env");
  makeData("prefix/share/gesturelab");
  lookup.executable = path("prefix/bin/gesturelab");
  const auto found = findDataDir(lookup);
  EXPECT_EQ(found.dir.root(), path("env"));
  EXPECT_EQ(found.source, DataSource::kEnvironment);
}

TEST_F(DataLookupTest, EmptyEnvironmentCountsAsUnset) {
  DataLookup lookup;
  lookup.environment = "";
  const std::string data = makeData("prefix/share/gesturelab");
  lookup.executable = path("prefix/bin/gesturelab");
  const auto found = findDataDir(lookup);
  EXPECT_EQ(found.dir.root(), data);
  EXPECT_EQ(found.source, DataSource::kExecutable);
}

TEST_F(DataLookupTest, InstalledLayoutNextToTheExecutable) {
  const std::string data = makeData("prefix/share/gesturelab");
  DataLookup lookup;
  lookup.executable = path("prefix/bin/gesturelab");
  EXPECT_EQ(findDataDir(lookup).dir.root(), data);
}

TEST_F(DataLookupTest, BuildTreeLayoutNextToTheExecutable) {
  const std::string data = makeData("build/share/gesturelab");
  DataLookup lookup;
  lookup.executable = path("build/gesturelab");
  const auto found = findDataDir(lookup);
  EXPECT_EQ(found.dir.root(), data);
  EXPECT_EQ(found.source, DataSource::kExecutable);
}

TEST_F(DataLookupTest, InstalledLayoutIsTriedBeforeTheBuildTreeLayout) {
  const std::string installed = makeData("prefix/share/gesturelab");
  makeData("prefix/bin/share/gesturelab");
  DataLookup lookup;
  lookup.executable = path("prefix/bin/gesturelab");
  EXPECT_EQ(findDataDir(lookup).dir.root(), installed);
}

TEST_F(DataLookupTest, IncompleteOptionIsAnErrorNamingItsSourceAndWhatIsMissing) {
  fs::create_directories(root_ / "partial/lexicon");
  DataLookup lookup;
  lookup.option = path("partial");
  lookup.environment = makeData("env");  // complete, but never used instead
  const std::string message = errorOf(lookup);
  EXPECT_NE(message.find(path("partial")), std::string::npos) << message;
  EXPECT_NE(message.find("from --data"), std::string::npos) << message;
  EXPECT_NE(message.find("presets.xml"), std::string::npos) << message;
  EXPECT_NE(message.find("agents/default.xml"), std::string::npos) << message;
  EXPECT_EQ(message.find("lexicon/"), std::string::npos) << message;  // it is there
}

TEST_F(DataLookupTest, IncompleteEnvironmentIsAnErrorNamingIt) {
  DataLookup lookup;
  lookup.environment = path("empty");
  fs::create_directories(lookup.environment.value());
  makeData("prefix/share/gesturelab");
  lookup.executable = path("prefix/bin/gesturelab");
  const std::string message = errorOf(lookup);
  EXPECT_NE(message.find(path("empty")), std::string::npos) << message;
  EXPECT_NE(message.find("from GESTURELAB_DATA"), std::string::npos) << message;
}

TEST_F(DataLookupTest, EmptyOptionIsAnError) {
  DataLookup lookup;
  lookup.option = "";
  makeData("prefix/share/gesturelab");
  lookup.executable = path("prefix/bin/gesturelab");
  EXPECT_NE(errorOf(lookup).find("--data"), std::string::npos);
}

TEST_F(DataLookupTest, NothingFoundListsThePlacesLooked) {
  DataLookup lookup;
  lookup.executable = path("prefix/bin/gesturelab");
  const std::string message = errorOf(lookup);
  EXPECT_NE(message.find(path("prefix/share/gesturelab")), std::string::npos) << message;
  EXPECT_NE(message.find(path("prefix/bin/share/gesturelab")), std::string::npos) << message;
  EXPECT_NE(message.find("--data"), std::string::npos) << message;
  EXPECT_NE(message.find("GESTURELAB_DATA"), std::string::npos) << message;
}

TEST(DataDir, PathsFollowTheInstalledLayout) {
  const DataDir d("/opt/x/share/gesturelab/");
  EXPECT_EQ(d.root(), "/opt/x/share/gesturelab");
  EXPECT_EQ(d.lexiconDir(), "/opt/x/share/gesturelab/lexicon");
  EXPECT_EQ(d.presetFile(), "/opt/x/share/gesturelab/presets.xml");
  EXPECT_EQ(d.agentFile(), "/opt/x/share/gesturelab/agents/default.xml");
  EXPECT_EQ(d.utterance("fig2"), "/opt/x/share/gesturelab/utterances/fig2.apml");
}

TEST(DataDir, MissingListsEveryAbsentEntry) {
  EXPECT_EQ(DataDir("/nonexistent/gesturelab").missing(),
            (std::vector<std::string>{"lexicon/", "presets.xml", "agents/default.xml"}));
}

// The build tree stages the source data in the installed layout (top-level CMakeLists.txt).
TEST(DataDir, StagedBuildTreeDataIsCompleteAndHasTheUtterances) {
  const DataDir& d = gesturelab::test_data::dataDir();
  EXPECT_TRUE(d.missing().empty()) << d.root();
  for (const char* name : {"fig2", "gurley_brown", "short_offer"})
    EXPECT_TRUE(fs::is_regular_file(d.utterance(name))) << d.utterance(name);
  EXPECT_TRUE(fs::is_regular_file(d.lexiconDir() + "/functions.xml"));
}

}  // namespace

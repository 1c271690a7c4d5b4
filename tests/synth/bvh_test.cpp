// BVH export (synth/export_bvh.cpp), checked with an independent minimal BVH reader: its own
// tokenizer and its own forward kinematics from the channels in file order. It uses none of the
// skeleton's FK or Euler code, so a convention mismatch between the writer and the BVH format
// shows up as wrong wrist positions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "synth/animation.h"
#include "synth/error.h"
#include "synth/export.h"
#include "synth/ik.h"
#include "synth/skeleton.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

// ---------------------------------------------------------------- independent BVH reader ----

using M3 = std::array<std::array<double, 3>, 3>;  // row-major
using V3 = std::array<double, 3>;

M3 identity() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }

M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

V3 mul(const M3& a, const V3& v) {
  V3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}

// Right-handed rotation by `deg` degrees about axis 0 = x, 1 = y, 2 = z.
M3 axisRotation(int axis, double deg) {
  const double a = deg * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
  M3 r = identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r[i][i] = c;
  r[i][j] = -s;
  r[j][i] = s;
  r[j][j] = c;
  return r;
}

struct BvhNode {
  std::string name;
  int parent = -1;
  V3 offset{};
  std::vector<std::string> channels;
  int first_channel = 0;
};

struct Bvh {
  std::vector<BvhNode> nodes;
  int num_channels = 0;
  int frames = 0;
  double frame_time = 0;
  std::vector<std::vector<double>> motion;
};

class Reader {
 public:
  explicit Reader(const std::string& text) {
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) toks_.push_back(tok);
  }

  Bvh read() {
    expect("HIERARCHY");
    expect("ROOT");
    node(-1);
    expect("MOTION");
    expect("Frames:");
    bvh_.frames = std::stoi(next());
    expect("Frame");
    expect("Time:");
    bvh_.frame_time = std::stod(next());
    for (int f = 0; f < bvh_.frames; ++f) {
      std::vector<double> row;
      for (int c = 0; c < bvh_.num_channels; ++c) row.push_back(std::stod(next()));
      bvh_.motion.push_back(row);
    }
    if (pos_ != toks_.size()) throw std::runtime_error("trailing tokens after MOTION data");
    return bvh_;
  }

 private:
  std::string next() {
    if (pos_ >= toks_.size()) throw std::runtime_error("unexpected end of BVH");
    return toks_[pos_++];
  }
  void expect(const std::string& want) {
    const std::string got = next();
    if (got != want) throw std::runtime_error("expected '" + want + "', got '" + got + "'");
  }
  V3 vec() {
    V3 v;
    for (double& x : v) x = std::stod(next());
    return v;
  }
  void node(int parent) {
    BvhNode n;
    n.name = next();
    n.parent = parent;
    expect("{");
    expect("OFFSET");
    n.offset = vec();
    expect("CHANNELS");
    const int count = std::stoi(next());
    for (int i = 0; i < count; ++i) n.channels.push_back(next());
    n.first_channel = bvh_.num_channels;
    bvh_.num_channels += count;
    const int me = static_cast<int>(bvh_.nodes.size());
    bvh_.nodes.push_back(n);
    for (;;) {
      const std::string t = next();
      if (t == "}") return;
      if (t == "JOINT") {
        node(me);
      } else if (t == "End") {
        expect("Site");
        expect("{");
        expect("OFFSET");
        vec();
        expect("}");
      } else {
        throw std::runtime_error("unexpected token '" + t + "'");
      }
    }
  }

  std::vector<std::string> toks_;
  std::size_t pos_ = 0;
  Bvh bvh_;
};

// World positions (file units) of every node in one frame: translation = OFFSET + position
// channels, rotation = the rotation channels multiplied in file order.
std::map<std::string, V3> worldPositions(const Bvh& bvh, const std::vector<double>& row) {
  std::vector<M3> rot(bvh.nodes.size());
  std::vector<V3> pos(bvh.nodes.size());
  std::map<std::string, V3> out;
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    V3 t = n.offset;
    M3 r = identity();
    for (std::size_t c = 0; c < n.channels.size(); ++c) {
      const double v = row[static_cast<std::size_t>(n.first_channel) + c];
      const std::string& ch = n.channels[c];
      const int axis = ch[0] - 'X';
      if (ch.substr(1) == "position") {
        t[static_cast<std::size_t>(axis)] += v;
      } else if (ch.substr(1) == "rotation") {
        r = mul(r, axisRotation(axis, v));
      } else {
        throw std::runtime_error("unknown channel " + ch);
      }
    }
    if (n.parent < 0) {
      pos[i] = t;
      rot[i] = r;
    } else {
      const auto p = static_cast<std::size_t>(n.parent);
      const V3 d = mul(rot[p], t);
      pos[i] = {pos[p][0] + d[0], pos[p][1] + d[1], pos[p][2] + d[2]};
      rot[i] = mul(rot[p], r);
    }
    out[n.name] = pos[i];
  }
  return out;
}

// --------------------------------------------------------------------- test animation ----

Animation makeAnimation(int frames) {
  Animation anim;
  anim.fps = 25;
  anim.duration = frames / 25.0;
  const BodyDimensions body;
  anim.skeleton = Skeleton::build(body);
  const Skeleton& skel = anim.skeleton;
  Pose pose = restPose(skel);
  const int chest = skel.find("chest");
  for (int k = 0; k < frames; ++k) {
    const double s = k / static_cast<double>(frames);
    pose.root = glm::dvec3(0.02 * s, body.hip_height + 0.01 * std::sin(6 * s), -0.01 * s);
    pose.local[0] = glm::dmat3(1.0);
    pose.local[static_cast<std::size_t>(chest)] =
        eulerZXYToMatrix({0.15 * std::sin(3 * s), 0.2 * s, -0.1 * s});
    AnimationFrame fr;
    fr.t = k / 25.0;
    for (Side side : {Side::Right, Side::Left}) {
      const std::string p = side == Side::Right ? "r_" : "l_";
      const double sd = side == Side::Right ? -1.0 : 1.0;
      const auto pos0 = forwardKinematics(skel, pose);
      ArmChain chain;
      chain.side = sd;
      chain.upper = body.upper_arm;
      chain.lower = body.forearm;
      chain.shoulder = pos0[static_cast<std::size_t>(skel.find(p + "shoulder"))];
      const glm::dvec3 target =
          chain.shoulder + glm::dvec3(sd * (0.1 * std::cos(7 * s) - 0.1), -0.35 + 0.5 * s,
                                      0.15 + 0.25 * std::sin(4 * s));
      const ArmSolution sol = solveArmIK(chain, target, 0.2 + 1.2 * s);
      const glm::dmat3 hand =
          handOrientation(side, {0.2 * std::sin(5 * s), 0.3, 1.0}, {-sd, 0.3 * s, 0.1});
      setArmPose(skel, pose, side, sol.elbow, sol.wrist, hand);
      const double c = 0.5 + 0.5 * std::sin(9 * s + sd);
      setHandCurl(skel, pose, side, {0.5 * c, c, c, c, c});
    }
    const auto pos = forwardKinematics(skel, pose);
    fr.root = pose.root;
    for (const glm::dmat3& m : pose.local) fr.euler.push_back(matrixToEulerZXY(m));
    fr.wrist[0] = pos[static_cast<std::size_t>(skel.find("r_wrist"))];
    fr.wrist[1] = pos[static_cast<std::size_t>(skel.find("l_wrist"))];
    fr.elbow[0] = pos[static_cast<std::size_t>(skel.find("r_elbow"))];
    fr.elbow[1] = pos[static_cast<std::size_t>(skel.find("l_elbow"))];
    anim.frames.push_back(fr);
  }
  return anim;
}

std::filesystem::path tempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesturelab_bvh_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BvhExport, IndependentReaderReproducesWristPositions) {
  const Animation anim = makeAnimation(40);
  const auto path = tempDir() / "anim.bvh";
  writeBvh(anim, path.string());
  const Bvh bvh = Reader(slurp(path)).read();

  EXPECT_EQ(bvh.frames, 40);
  EXPECT_NEAR(bvh.frame_time, 0.04, 1e-9);
  EXPECT_EQ(bvh.nodes.size(), anim.skeleton.joints.size());
  EXPECT_EQ(bvh.nodes.front().name, "pelvis");
  EXPECT_EQ(bvh.nodes.front().channels.size(), 6u);
  EXPECT_EQ(bvh.num_channels, static_cast<int>(6 + 3 * (anim.skeleton.joints.size() - 1)));

  for (std::size_t f = 0; f < anim.frames.size(); ++f) {
    const auto world = worldPositions(bvh, bvh.motion[f]);
    const char* names[2] = {"r_wrist", "l_wrist"};
    for (int s = 0; s < 2; ++s) {
      const V3 cm = world.at(names[s]);
      const glm::dvec3 m(cm[0] / 100.0, cm[1] / 100.0, cm[2] / 100.0);
      EXPECT_LT(glm::length(m - anim.frames[f].wrist[s]), 1e-3) << "frame " << f << " " << names[s];
    }
    const V3 root = world.at("pelvis");
    EXPECT_LT(glm::length(glm::dvec3(root[0], root[1], root[2]) / 100.0 - anim.frames[f].root),
              1e-6);
  }
  std::filesystem::remove_all(path.parent_path());
}

// The outside-reader check: a synthesized utterance exported as BVH and as JSON, the BVH read back
// by the independent reader above, gives the JSON file's wrist positions within 1 mm on every
// frame.
TEST(BvhExport, SynthesizedUtteranceMatchesItsJson) {
  for (const char* preset : {"neutral", "strong"}) {
    Expressivity e = testing::defaultAgent().defaults;
    if (std::string(preset) == "strong") {
      e.oac = 1.0;
      e.spc = 1.0;
      e.pwr = 1.0;
      e.rep = 1.0;
    }
    const Animation anim = testing::synthesizeBuiltin("gurley_brown", e);
    const auto dir = tempDir();
    writeBvh(anim, (dir / "u.bvh").string());
    writeAnimationJson(anim, (dir / "u.json").string());
    const Animation json = readAnimationJson((dir / "u.json").string());
    const Bvh bvh = Reader(slurp(dir / "u.bvh")).read();
    ASSERT_EQ(bvh.frames, static_cast<int>(json.frames.size()));
    ASSERT_GT(json.frames.size(), 100u);
    double worst = 0;
    for (std::size_t f = 0; f < json.frames.size(); ++f) {
      const auto world = worldPositions(bvh, bvh.motion[f]);
      const char* names[2] = {"r_wrist", "l_wrist"};
      for (int s = 0; s < 2; ++s) {
        const V3 cm = world.at(names[s]);
        const glm::dvec3 m(cm[0] / 100.0, cm[1] / 100.0, cm[2] / 100.0);
        worst = std::max(worst, glm::length(m - json.frames[f].wrist[s]));
      }
    }
    EXPECT_LT(worst, 1e-3) << preset;
    std::filesystem::remove_all(dir);
  }
}

TEST(BvhExport, RestOffsetsAreInCentimetres) {
  const Animation anim = makeAnimation(1);
  const auto path = tempDir() / "rest.bvh";
  writeBvh(anim, path.string());
  const Bvh bvh = Reader(slurp(path)).read();
  for (const BvhNode& n : bvh.nodes) {
    if (n.name == "r_elbow") {
      EXPECT_NEAR(n.offset[1], -100.0 * BodyDimensions{}.upper_arm, 1e-6);
    }
  }
  std::filesystem::remove_all(path.parent_path());
}

TEST(BvhExport, MissingDirectoryThrowsAndLeavesNoFile) {
  const Animation anim = makeAnimation(2);
  const auto dir = tempDir() / "does_not_exist";
  const auto path = dir / "x.bvh";
  EXPECT_THROW(writeBvh(anim, path.string()), SynthError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(dir));
  std::filesystem::remove_all(dir.parent_path());
}

TEST(BvhExport, EmptyAnimationIsRejected) {
  Animation anim = makeAnimation(1);
  anim.frames.clear();
  const auto path = tempDir() / "empty.bvh";
  EXPECT_THROW(writeBvh(anim, path.string()), SynthError);
  EXPECT_FALSE(std::filesystem::exists(path));
  std::filesystem::remove_all(path.parent_path());
}

}  // namespace
}  // namespace gesturelab::synth

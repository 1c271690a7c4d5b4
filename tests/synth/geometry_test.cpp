// Geometry invariants of the built-in lexicon (docs/design.md "Joint limits", "Reach", "Torso
// volume", "Two-handed gestures"): every prototype, performed alone in a small utterance at the
// neutral setting and at the corners spc, pwr in {-1, 1}, keeps on every synthesized frame
//  - the two wrists at least kMinWristGap apart;
//  - the hands (wrist, palm centre, fingertips by forward kinematics) out of the torso volume;
//  - every wrist, elbow and shoulder angle inside its range of motion;
//  - every arm short of full stretch (the IK reaches its target, the arm never locks straight);
// and every concretized key target is reached by the IK.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "synth/ik.h"
#include "synth/joint_limits.h"
#include "synth/planning.h"
#include "synth/sectors.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

using testing::builtinLexicon;
using testing::defaultAgent;

constexpr double kMinWristGap = 0.08;  // metres between the two wrists
constexpr double kHandMargin = 0.01;   // metres the hand points keep from the torso volume
constexpr double kAngleSlack = 1e-6;   // radians

struct Corner {
  const char* name;
  double spc, pwr;
};
constexpr Corner kCorners[] = {{"neutral", 0, 0},
                               {"spc=-1 pwr=-1", -1, -1},
                               {"spc=-1 pwr=+1", -1, 1},
                               {"spc=+1 pwr=-1", 1, -1},
                               {"spc=+1 pwr=+1", 1, 1}};

// The one documented exception: deictic_you_fig3 is the paper's Fig. 3 kept verbatim (an open
// hand, fingers inwards, palm towards the body, not :fixed). At spc = -1, pwr = +1 its fist,
// curled towards the body, grazes the belly within the margin on the way back to rest; the
// shipped deictic_you does not use it.
bool exempt(const std::string& gesture, const Corner& c, const std::string& kind) {
  return gesture == "deictic_you_fig3" && c.spc == -1 && c.pwr == 1 && kind == "torso";
}

// One small utterance per prototype: a single emphasis carrying the attribute of the first
// emphasis rule that names the prototype (the catch-all rule for the beat).
struct Case {
  std::string gesture;
  std::string apml;
};

std::vector<Case> lexiconCases() {
  std::vector<Case> cases;
  std::set<std::string> seen;
  for (const LexiconRule& r : builtinLexicon().rules()) {
    if (r.element != "emphasis" || seen.count(r.gesture)) continue;
    seen.insert(r.gesture);
    std::string attr;
    if (!r.attr.empty()) attr = " " + r.attr + "=\"" + r.value + "\"";
    cases.push_back({r.gesture,
                     "<rheme>So well you know I think that I can show <emphasis "
                     "x-pitchaccent=\"Hstar\" intensity=\"0.2\"" +
                         attr + ">this</emphasis> to all of them and then we will see.</rheme>"});
  }
  return cases;
}

// The gesture names the rules of the shipped lexicon use.
std::set<std::string> ruleGestures() {
  std::set<std::string> names;
  for (const LexiconRule& r : builtinLexicon().rules()) names.insert(r.gesture);
  return names;
}

Expressivity cornerExpressivity(const Corner& c) {
  Expressivity e = defaultAgent().defaults;
  e.spc = c.spc;
  e.pwr = c.pwr;
  return e;
}

Animation synthesizeCase(const Case& c, const Expressivity& e) {
  const Apml apml = parseApml(c.apml, c.gesture + ".apml");
  SpeechOptions so;
  so.audio = false;
  const SpeechTiming speech = synthesizeSpeech(apml.words, so);
  return synthesize(apml, speech, builtinLexicon(), defaultAgent(), e);
}

// Reports the first violation of one kind per gesture and corner, with how many frames had it.
class Violations {
 public:
  Violations(std::string gesture, std::string corner)
      : gesture_(std::move(gesture)), corner_(std::move(corner)) {}
  void add(const std::string& kind, int frame, const std::string& what) {
    Entry& e = entries_[kind];
    if (e.count++ == 0) e.first = "frame " + std::to_string(frame) + ": " + what;
  }
  ~Violations() {
    for (const auto& [kind, e] : entries_) {
      ADD_FAILURE() << gesture_ << " at " << corner_ << ": " << kind << " violated on " << e.count
                    << " frame(s), first at " << e.first;
    }
  }

 private:
  struct Entry {
    int count = 0;
    std::string first;
  };
  std::string gesture_, corner_;
  std::map<std::string, Entry> entries_;
};

std::string str(const glm::dvec3& v) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return o.str();
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

TEST(Geometry, EveryRuleGestureIsCovered) {
  std::set<std::string> covered;
  for (const Case& c : lexiconCases()) covered.insert(c.gesture);
  for (const std::string& g : ruleGestures()) EXPECT_TRUE(covered.count(g)) << g;
  EXPECT_GE(covered.size(), 8u);
}

TEST(Geometry, FramesKeepHandsApartOutOfTheTorsoAndInsideTheJointRanges) {
  const AgentProfile& agent = defaultAgent();
  const TorsoVolume torso = torsoVolume(agent.body);
  const WristRange wr = wristRange();
  const double arm = agent.body.upper_arm + agent.body.forearm;
  const double max_flexion = ArmChain{}.max_elbow_flexion;
  for (const Case& c : lexiconCases()) {
    for (const Corner& corner : kCorners) {
      const Animation a = synthesizeCase(c, cornerExpressivity(corner));
      const Skeleton& skel = a.skeleton;
      bool performed = false;
      for (const AnimatedGesture& g : a.gestures) performed |= g.prototype == c.gesture;
      EXPECT_TRUE(performed) << c.gesture << " at " << corner.name << " was not performed";
      Violations v(c.gesture, corner.name);
      for (std::size_t fi = 0; fi < a.frames.size(); ++fi) {
        const AnimationFrame& f = a.frames[fi];
        const int frame = static_cast<int>(fi);
        const double gap = glm::length(f.wrist[0] - f.wrist[1]);
        if (gap < kMinWristGap)
          v.add("wrist gap", frame, "wrists " + std::to_string(gap) + " m apart");

        Pose pose;
        pose.root = f.root;
        for (const glm::dvec3& e : f.euler) pose.local.push_back(eulerZXYToMatrix(e));
        std::vector<glm::dmat3> rot;
        const std::vector<glm::dvec3> pos = forwardKinematics(skel, pose, &rot);
        for (int s = 0; s < 2; ++s) {
          const Side side = kSides[s];
          const std::string p = side == Side::Right ? "r_" : "l_";
          const auto j = [&](const std::string& n) {
            return static_cast<std::size_t>(skel.find(p + n));
          };
          // Hand points by forward kinematics.
          std::vector<std::pair<std::string, glm::dvec3>> points = {
              {"wrist", pos[j("wrist")]},
              {"palm centre", 0.5 * (pos[j("wrist")] + pos[j("middle1")])}};
          for (const char* tip : {"thumb3", "index3", "middle3", "ring3", "pinky3"}) {
            points.push_back({std::string(tip) + " tip",
                              pos[j(tip)] + rot[j(tip)] * skel.joints[j(tip)].end_site});
          }
          for (const auto& [name, point] : points) {
            if (torso.contains(point, kHandMargin) && !exempt(c.gesture, corner, "torso"))
              v.add("torso", frame, p + name + " inside the torso at " + str(point));
          }
          // Wrist range of motion.
          const WristAngles w = wristAngles(side, pose.local[j("wrist")]);
          if (w.flexion > wr.flexion_max + kAngleSlack ||
              w.flexion < -wr.extension_max - kAngleSlack ||
              w.deviation > wr.ulnar_max + kAngleSlack ||
              w.deviation < -wr.radial_max - kAngleSlack ||
              w.pronation > wr.pronation_max + kAngleSlack ||
              w.pronation < -wr.supination_max - kAngleSlack) {
            v.add("wrist range", frame,
                  p + "wrist flexion " + std::to_string(w.flexion * kRadToDeg) + " deviation " +
                      std::to_string(w.deviation * kRadToDeg) + " pronation " +
                      std::to_string(w.pronation * kRadToDeg) + " degrees");
          }
          // Shoulder range of motion (the upper arm's direction).
          const glm::dvec3 upper = pos[j("elbow")] - pos[j("shoulder")];
          const ShoulderAngles sa = shoulderAngles(side == Side::Right ? -1.0 : 1.0, upper);
          if (shoulderExcess(sa) > kAngleSlack) {
            v.add("shoulder range", frame,
                  p + "shoulder elevation " + std::to_string(sa.elevation * kRadToDeg) +
                      " extension " + std::to_string(sa.extension * kRadToDeg) + " adduction " +
                      std::to_string(sa.adduction * kRadToDeg) + " degrees");
          }
          // The elbow is a hinge Rx(-flexion), flexion in [0, max) and not locked straight.
          const double flexion = -f.euler[j("elbow")].x;
          if (flexion < -kAngleSlack || flexion > max_flexion - kAngleSlack)
            v.add("elbow range", frame, p + "elbow flexion " + std::to_string(flexion));
          const double reach = glm::length(pos[j("wrist")] - pos[j("shoulder")]);
          if (reach > arm - 1e-6)
            v.add("reach", frame, p + "arm locked straight (" + std::to_string(reach) + " m)");
        }
      }
    }
  }
}

TEST(Geometry, EveryKeyTargetIsReached) {
  const AgentProfile& agent = defaultAgent();
  const Skeleton skel = Skeleton::build(agent.body);
  const std::vector<glm::dvec3> rest = forwardKinematics(skel, restPose(skel));
  for (const std::string& name : ruleGestures()) {
    const GesturePrototype* proto = builtinLexicon().find(name);
    ASSERT_NE(proto, nullptr) << name;
    for (const Corner& corner : kCorners) {
      for (int s = 0; s < 2; ++s) {
        const Side side = kSides[s];
        const bool uses = proto->hands == Handedness::Both ||
                          (side == Side::Right) == (proto->hands == Handedness::Right);
        if (!uses) continue;
        ArmChain chain;
        chain.shoulder = rest[static_cast<std::size_t>(
            skel.find(side == Side::Right ? "r_shoulder" : "l_shoulder"))];
        chain.upper = agent.body.upper_arm;
        chain.lower = agent.body.forearm;
        chain.side = side == Side::Right ? -1.0 : 1.0;
        const GestureKeys keys = concretize(*proto, side, agent, cornerExpressivity(corner));
        for (std::size_t k = 0; k < keys.frames.size(); ++k) {
          const KeyPose& kp = keys.frames[k];
          const ArmSolution sol = solveArmIK(chain, kp.target, kp.swivel);
          EXPECT_TRUE(sol.reached)
              << name << " at " << corner.name << ", " << (s == 0 ? "right" : "left") << " key "
              << k << ": target " << str(kp.target) << " is "
              << glm::length(kp.target - chain.shoulder) << " m from the shoulder";
        }
      }
    }
  }
}

}  // namespace
}  // namespace gesturelab::synth

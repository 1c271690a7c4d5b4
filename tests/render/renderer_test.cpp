// The offscreen body renderer and its mannequin: geometry invariants, camera conventions, and
// what a rendered frame must show (flat-colour test mode: every material one exact colour, wrist
// markers drawn over everything).
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "render/error.h"
#include "render/image.h"
#include "render/mesh.h"
#include "synth/animation.h"
#include "synth/camera.h"
#include "synth/skeleton.h"
#include "tests/synth/test_support.h"

namespace gesturelab::render {
namespace {

using synth::Animation;
using synth::AnimationFrame;
using synth::Expressivity;

// ---------------------------------------------------------------------------------------------
// Helpers

// The paper's Fig. 2 utterance with its deictic performed as Fig. 3 encodes it (the lexicon's
// deictic_you_fig3, deictic="you-fig3"): an open hand that power closes, held in front of the
// lower chest, below the chest patch the shading test samples.
const Animation& animation(const std::string& key) {
  static std::map<std::string, Animation> cache;
  auto it = cache.find(key);
  if (it == cache.end()) {
    Expressivity e;
    if (key == "spc+1") e.spc = 1.0;
    if (key == "pwr+1") e.pwr = 1.0;
    const synth::testing::Utterance& u = synth::testing::utterance("fig2");
    synth::Apml apml = u.apml;
    for (synth::ApmlTag& tag : apml.tags) {
      auto d = tag.attrs.find("deictic");
      if (d != tag.attrs.end() && d->second == "you") d->second = "you-fig3";
    }
    it = cache
             .emplace(key, synth::synthesize(apml, u.speech, synth::testing::builtinLexicon(),
                                             synth::testing::defaultAgent(), e))
             .first;
  }
  return it->second;
}

// The frame nearest the first stroke end of the first gesture.
std::size_t firstStrokeEndFrame(const Animation& a) {
  const double t = a.gestures.at(0).stroke_ends.at(0);
  return std::min(a.frames.size() - 1, static_cast<std::size_t>(std::lround(t * a.fps)));
}

bool isColour(const Image& img, int x, int y, const Rgb& c) {
  const std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4];
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

struct Blob {
  int count = 0;
  glm::dvec2 centroid{0.0};  // pixel centres at +0.5, like BodyRenderer::project
};

// All pixels of exactly colour `c`.
Blob findColour(const Image& img, const Rgb& c) {
  Blob b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (!isColour(img, x, y, c)) continue;
      ++b.count;
      b.centroid += glm::dvec2(x + 0.5, y + 0.5);
    }
  }
  if (b.count > 0) b.centroid /= static_cast<double>(b.count);
  return b;
}

int countDifferentPixels(const Image& a, const Image& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    if (a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] ||
        a.rgba[i + 2] != b.rgba[i + 2]) {
      ++n;
    }
  }
  return n;
}

// A hand's silhouette: its material or its wrist marker (drawn over it).
std::vector<bool> handMask(const Image& img, int side) {
  const Rgb hand = flatColour(side == 0 ? Material::HandRight : Material::HandLeft);
  const Rgb marker = flatColour(side == 0 ? Material::MarkerRight : Material::MarkerLeft);
  std::vector<bool> mask(static_cast<std::size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      mask[static_cast<std::size_t>(y) * img.width + x] =
          isColour(img, x, y, hand) || isColour(img, x, y, marker);
    }
  }
  return mask;
}

const Rgb& markerColour(int side) {
  static const Rgb r = flatColour(Material::MarkerRight), l = flatColour(Material::MarkerLeft);
  return side == 0 ? r : l;
}

// A frame (as the interpolator writes one) from a pose: both arms spread out to the sides.
AnimationFrame armsSpreadFrame(const synth::Skeleton& skel) {
  synth::Pose pose = synth::restPose(skel);
  const std::vector<glm::dvec3> rest = synth::forwardKinematics(skel, pose);
  for (const synth::Side side : {synth::Side::Right, synth::Side::Left}) {
    const double sx = side == synth::Side::Right ? -1.0 : 1.0;
    const glm::dvec3 shoulder = rest[static_cast<std::size_t>(
        skel.find(side == synth::Side::Right ? "r_shoulder" : "l_shoulder"))];
    const glm::dvec3 out = glm::normalize(glm::dvec3(sx, 0.25, 0.2));
    const glm::dvec3 elbow = shoulder + 0.29 * glm::normalize(out + glm::dvec3(0, -0.15, 0));
    const glm::dvec3 wrist = elbow + 0.26 * out;
    synth::setArmPose(skel, pose, side, elbow, wrist,
                      synth::handOrientation(side, out, glm::dvec3(0, 0, 1)));
  }
  AnimationFrame f;
  f.root = pose.root;
  for (const glm::dmat3& m : pose.local) f.euler.push_back(synth::matrixToEulerZXY(m));
  const std::vector<glm::dvec3> pos = synth::forwardKinematics(skel, pose);
  f.wrist[0] = pos[static_cast<std::size_t>(skel.find("r_wrist"))];
  f.wrist[1] = pos[static_cast<std::size_t>(skel.find("l_wrist"))];
  return f;
}

// The subject() of the RenderError that f() throws; "(no RenderError)" when it throws none.
template <typename F>
std::string subjectOf(F f) {
  try {
    f();
  } catch (const RenderError& e) {
    return e.subject();
  }
  return "(no RenderError)";
}

RenderOptions flatOptions(int w = 640, int h = 480) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.flat_colour = true;
  return o;
}

// One renderer per mode for the whole suite (context creation and shader compilation are the
// slow part); all tests run on gtest's one thread.
class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const synth::Skeleton& skel = animation("neutral").skeleton;
    flat_ = std::make_unique<BodyRenderer>(skel, flatOptions());
    lit_ = std::make_unique<BodyRenderer>(skel, RenderOptions{});
  }
  static void TearDownTestSuite() {
    flat_.reset();
    lit_.reset();
  }
  static Image renderFlat(const AnimationFrame& f, double mouth = 0.0) {
    Image img;
    flat_->render(f, mouth, img);
    return img;
  }
  static std::unique_ptr<BodyRenderer> flat_, lit_;
};
std::unique_ptr<BodyRenderer> RendererTest::flat_;
std::unique_ptr<BodyRenderer> RendererTest::lit_;

// ---------------------------------------------------------------------------------------------
// Mesh

TEST(MannequinTest, StaysWithinTheTriangleBudget) {
  const Mannequin m = buildMannequin(animation("neutral").skeleton);
  EXPECT_LE(m.triangleCount(), 10000u);
  EXPECT_GE(m.triangleCount(), 1000u);  // not degenerate either
}

TEST(MannequinTest, HasEveryRequiredPartOnItsJoint) {
  const synth::Skeleton& skel = animation("neutral").skeleton;
  const Mannequin m = buildMannequin(skel);
  std::map<std::string, const PartMesh*> by_name;
  for (const PartMesh& p : m.parts) by_name[p.name] = &p;
  const auto expectPart = [&](const std::string& name, const std::string& joint) {
    const auto it = by_name.find(name);
    ASSERT_NE(it, by_name.end()) << "no part " << name;
    EXPECT_EQ(it->second->joint, skel.find(joint)) << name;
    EXPECT_GT(it->second->triangleCount(), 0u) << name;
  };
  for (const char* s : {"r_", "l_"}) {
    const std::string p = s;
    for (const char* f : {"thumb", "index", "middle", "ring", "pinky"}) {
      for (int k = 1; k <= 3; ++k) {
        const std::string j = p + f + std::to_string(k);
        expectPart(j, j);  // five fingers of three phalanges, each on its joint
      }
    }
    expectPart(p + "palm", p + "wrist");
    expectPart(p + "upper_arm", p + "shoulder");
    expectPart(p + "forearm", p + "elbow");
    expectPart(p + "shoulder", p + "clavicle");  // a sphere about the shoulder joint
    expectPart(p + "eye", "head");
    expectPart(p + "pupil", "head");
    expectPart(p + "wrist_marker", p + "wrist");
  }
  for (const char* head_part : {"head", "nose", "mouth", "hair"}) expectPart(head_part, "head");
  expectPart("neck", "neck");
  expectPart("trousers", "pelvis");
  ASSERT_NE(by_name.find("shirt"), by_name.end());
  EXPECT_EQ(by_name["mouth"]->attachment, Attachment::Mouth);
  for (const char* eye : {"r_eye", "r_pupil"})
    EXPECT_EQ(by_name[eye]->attachment, Attachment::RightEye) << eye;
  for (const char* eye : {"l_eye", "l_pupil"})
    EXPECT_EQ(by_name[eye]->attachment, Attachment::LeftEye) << eye;
  EXPECT_EQ(by_name["r_wrist_marker"]->attachment, Attachment::WristMarker);
  EXPECT_EQ(by_name["r_index2"]->material, Material::HandRight);
  EXPECT_EQ(by_name["l_palm"]->material, Material::HandLeft);
}

TEST(MannequinTest, PartsAreClosedSmoothAndWoundOutwards) {
  const synth::Skeleton& skel = animation("neutral").skeleton;
  const Mannequin m = buildMannequin(skel);
  for (const PartMesh& p : m.parts) {
    SCOPED_TRACE(p.name);
    ASSERT_EQ(p.positions.size(), p.normals.size());
    ASSERT_EQ(p.indices.size() % 3, 0u);
    ASSERT_TRUE(p.skin.empty() || p.skin.size() == p.positions.size());
    for (const glm::vec3& n : p.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;  // directed edges
    int inward = 0;
    for (std::size_t t = 0; t < p.indices.size(); t += 3) {
      const std::uint32_t a = p.indices[t], b = p.indices[t + 1], c = p.indices[t + 2];
      ASSERT_LT(std::max({a, b, c}), p.positions.size());
      const glm::vec3 face =
          glm::cross(p.positions[b] - p.positions[a], p.positions[c] - p.positions[a]);
      if (glm::dot(face, p.normals[a] + p.normals[b] + p.normals[c]) < 0) ++inward;
      ++edges[{a, b}];
      ++edges[{b, c}];
      ++edges[{c, a}];
    }
    EXPECT_EQ(inward, 0) << "triangles wound against their normals";
    // Closed and consistently wound: every directed edge once, and its reverse once.
    for (const auto& [e, n] : edges) {
      ASSERT_EQ(n, 1);
      ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
    }
  }
}

TEST(MannequinTest, MissingJointIsARenderError) {
  synth::Skeleton skel = animation("neutral").skeleton;
  skel.joints[static_cast<std::size_t>(skel.find("l_pinky3"))].name = "l_little3";
  EXPECT_THROW(buildMannequin(skel), RenderError);
}

// ---------------------------------------------------------------------------------------------
// Camera

TEST_F(RendererTest, ProjectFollowsTheImageConventions) {
  const glm::dvec2 c = flat_->project({0.0, kCameraHeight, 0.0});
  EXPECT_NEAR(c.x, 320.0, 1e-9);
  EXPECT_NEAR(c.y, 240.0, 1e-9);
  // The camera faces the agent: the agent's left (+x) is on the image's right; up is up.
  EXPECT_GT(flat_->project({0.3, kCameraHeight, 0.0}).x, c.x + 10);
  EXPECT_LT(flat_->project({0.0, kCameraHeight + 0.3, 0.0}).y, c.y - 10);
  // Nearer points look larger.
  EXPECT_GT(flat_->project({0.3, kCameraHeight, 0.3}).x,
            flat_->project({0.3, kCameraHeight, 0.0}).x);
}

TEST(RendererCameraTest, ExtremePeripheryStaysInFrame) {
  const synth::Skeleton& skel = animation("neutral").skeleton;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{640, 480}, {1280, 720}, {480, 480}}) {
    BodyRenderer r(skel, flatOptions(w, h));
    // Wrists up to 0.75 m from the midline and 1.9 m high, 0.3 m in front of the body; the
    // waist (0.85 m) on the body's plane, 0.9 m in front of it (nearer points spread further).
    for (const double x : {-0.75, 0.0, 0.75}) {
      for (const double z : {0.0, 0.3}) {
        for (const double y : {z > 0 ? 0.9 : 0.85, 1.9}) {
          const glm::dvec2 p = r.project({x, y, z});
          EXPECT_GE(p.x, 0.0) << w << "x" << h << " " << x << "," << y << "," << z;
          EXPECT_LE(p.x, w);
          EXPECT_GE(p.y, 0.0) << w << "x" << h << " " << x << "," << y << "," << z;
          EXPECT_LE(p.y, h);
        }
      }
    }
    // Waist-up: the head and hips are in the picture, the knees are not.
    EXPECT_GT(r.project({0.0, 0.5, 0.0}).y, h);
  }
}

// The renderer sees through synth/camera.h's camera: BodyRenderer::project and
// synth::projectToPixels give the same pixels for points over the whole frame, at several sizes
// and aspects (what `gesturelab compare` measures is what the clips show).
TEST(RendererCameraTest, ProjectEqualsTheSynthesisCameraProjection) {
  const synth::Skeleton& skel = animation("neutral").skeleton;
  for (const auto& [w, h] :
       std::vector<std::pair<int, int>>{{640, 480}, {1280, 720}, {480, 480}, {320, 640}}) {
    const BodyRenderer r(skel, flatOptions(w, h));
    for (const double x : {-0.9, -0.3, 0.0, 0.45}) {
      for (const double y : {0.6, 1.1, kCameraHeight, 2.1}) {
        for (const double z : {-0.4, 0.0, 0.35, 1.2}) {
          const glm::dvec2 p = r.project({x, y, z});
          const glm::dvec2 q = synth::projectToPixels({x, y, z}, w, h);
          EXPECT_NEAR(p.x, q.x, 1e-9) << w << "x" << h << " " << x << "," << y << "," << z;
          EXPECT_NEAR(p.y, q.y, 1e-9) << w << "x" << h << " " << x << "," << y << "," << z;
        }
      }
    }
    const glm::dmat4 m = synth::cameraViewProjection(w, h), n = r.viewProjection();
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(m[c][k], n[c][k]) << c << "," << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Rendering

TEST_F(RendererTest, ImageHasTheRequestedSizeAndBackgroundCorners) {
  const AnimationFrame& f = animation("neutral").frames.at(0);
  Image img;
  img.rgba.assign(7, 0);  // any previous content is replaced
  flat_->render(f, 0.0, img);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  ASSERT_EQ(img.rgba.size(), 640u * 480u * 4u);
  BodyRenderer small(animation("neutral").skeleton, flatOptions(320, 240));
  Image s;
  small.render(f, 0.0, s);
  ASSERT_EQ(s.width, 320);
  ASSERT_EQ(s.height, 240);
  ASSERT_EQ(s.rgba.size(), 320u * 240u * 4u);
  Image lit;
  lit_->render(f, 0.0, lit);
  for (const Image* im : {&img, &s, &lit}) {
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{
             {0, 0}, {im->width - 1, 0}, {0, im->height - 1}, {im->width - 1, im->height - 1}}) {
      EXPECT_TRUE(isColour(*im, x, y, im == &lit ? kLitBackground : kFlatBackground))
          << x << "," << y;
      EXPECT_EQ(im->rgba[(static_cast<std::size_t>(y) * im->width + x) * 4 + 3], 255);
    }
  }
  // The mannequin is there: far more than a few pixels differ from the background.
  EXPECT_GT(img.width * img.height - findColour(img, kFlatBackground).count, 20000);
}

TEST_F(RendererTest, RenderedWristLandsOnTheProjectedJsonWrist) {
  for (const char* key : {"neutral", "spc+1", "pwr+1"}) {
    const Animation& a = animation(key);
    const std::size_t k = firstStrokeEndFrame(a);
    std::set<std::size_t> frames = {0, k / 2, k, k + 3, k + 8, a.frames.size() - 1};
    for (const std::size_t i : frames) {
      if (i >= a.frames.size()) continue;
      const AnimationFrame& f = a.frames[i];
      const Image img = renderFlat(f);
      const glm::dvec2 p0 = flat_->project(f.wrist[0]), p1 = flat_->project(f.wrist[1]);
      ASSERT_GT(glm::length(p0 - p1), 20.0) << "markers would overlap; pick other frames";
      for (int s = 0; s < 2; ++s) {
        SCOPED_TRACE(std::string(key) + " frame " + std::to_string(i) + " side " +
                     std::to_string(s));
        const glm::dvec2 expected = s == 0 ? p0 : p1;
        const Blob b = findColour(img, markerColour(s));
        ASSERT_GT(b.count, 12) << "wrist marker not found";
        EXPECT_LE(glm::length(b.centroid - expected), 2.0)
            << "marker at " << b.centroid.x << "," << b.centroid.y << ", projected wrist at "
            << expected.x << "," << expected.y;
      }
    }
  }
}

TEST_F(RendererTest, WristMarkersFollowAPoseFarFromTheBody) {
  const AnimationFrame f = armsSpreadFrame(animation("neutral").skeleton);
  const Image img = renderFlat(f);
  for (int s = 0; s < 2; ++s) {
    const glm::dvec2 expected = flat_->project(f.wrist[s]);
    const Blob b = findColour(img, markerColour(s));
    ASSERT_GT(b.count, 12);
    EXPECT_LE(glm::length(b.centroid - expected), 2.0) << "side " << s;
    // The agent's right hand (x < 0) is on the image's left.
    EXPECT_EQ(expected.x < 320.0, s == 0);
  }
}

TEST_F(RendererTest, SpatialExtentMovesTheGesturingHandAtTheStrokeEnd) {
  const Animation& n = animation("neutral");
  const Animation& w = animation("spc+1");
  const std::size_t k = firstStrokeEndFrame(n);
  ASSERT_EQ(k, firstStrokeEndFrame(w));
  ASSERT_EQ(n.gestures.at(0).hands, synth::Handedness::Right);
  const Image a = renderFlat(n.frames[k]), b = renderFlat(w.frames[k]);
  EXPECT_GT(countDifferentPixels(a, b), 200);
  // The right (gesturing) hand moves by what the animation says, and visibly.
  const Blob ra = findColour(a, markerColour(0)), rb = findColour(b, markerColour(0));
  const glm::dvec2 moved = rb.centroid - ra.centroid;
  const glm::dvec2 expected =
      flat_->project(w.frames[k].wrist[0]) - flat_->project(n.frames[k].wrist[0]);
  EXPECT_GT(glm::length(moved), 5.0);
  EXPECT_LE(glm::length(moved - expected), 2.0);
  // The left hand rests in both.
  const Blob la = findColour(a, markerColour(1)), lb = findColour(b, markerColour(1));
  EXPECT_LE(glm::length(la.centroid - lb.centroid), 1.0);
}

TEST_F(RendererTest, PowerClosesTheHandIntoAFist) {
  const Animation& open = animation("neutral");
  const Animation& fist = animation("pwr+1");
  const std::size_t k = firstStrokeEndFrame(open);
  ASSERT_EQ(k, firstStrokeEndFrame(fist));
  ASSERT_LT(open.frames[k].hand_closure[0], 0.2);
  ASSERT_GT(fist.frames[k].hand_closure[0], 0.8);
  const std::vector<bool> mo = handMask(renderFlat(open.frames[k]), 0);
  const std::vector<bool> mf = handMask(renderFlat(fist.frames[k]), 0);
  const auto count = [](const std::vector<bool>& m) {
    return std::count(m.begin(), m.end(), true);
  };
  std::size_t differ = 0;
  for (std::size_t i = 0; i < mo.size(); ++i) differ += mo[i] != mf[i];
  EXPECT_GT(count(mo), 300);
  EXPECT_LT(count(mf), count(mo) * 0.8)
      << "open " << count(mo) << " px, fist " << count(mf) << " px";
  EXPECT_GT(differ, 150u);
}

TEST_F(RendererTest, MouthOpeningChangesOnlyTheFace) {
  const Animation& a = animation("neutral");
  const AnimationFrame& f = a.frames[firstStrokeEndFrame(a)];
  const Image closed = renderFlat(f, 0.0), half = renderFlat(f, 0.5), open = renderFlat(f, 1.0);
  const Rgb mouth = flatColour(Material::Mouth);
  const int c0 = findColour(closed, mouth).count, c5 = findColour(half, mouth).count,
            c1 = findColour(open, mouth).count;
  EXPECT_GT(c1, 2 * c0);
  EXPECT_GT(c5, c0);
  EXPECT_GT(c1, c5);
  // Every changed pixel is near the mouth: within 25 px of the mouth pixels' centroid.
  const glm::dvec2 centre = findColour(open, mouth).centroid;
  int changed = 0;
  for (int y = 0; y < open.height; ++y) {
    for (int x = 0; x < open.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * open.width + x) * 4;
      if (std::equal(&open.rgba[i], &open.rgba[i] + 4, &closed.rgba[i])) continue;
      ++changed;
      EXPECT_LE(glm::length(glm::dvec2(x + 0.5, y + 0.5) - centre), 25.0) << x << "," << y;
    }
  }
  EXPECT_GT(changed, 20);
  // And the mouth is on the face: the head joint projects above it, within a head's height.
  std::vector<glm::dmat3> rot;
  synth::Pose pose = synth::restPose(a.skeleton);
  for (std::size_t j = 0; j < pose.local.size(); ++j)
    pose.local[j] = synth::eulerZXYToMatrix(f.euler[j]);
  pose.root = f.root;
  const auto pos = synth::forwardKinematics(a.skeleton, pose, &rot);
  const glm::dvec2 head = flat_->project(pos[static_cast<std::size_t>(a.skeleton.find("head"))]);
  EXPECT_NEAR(centre.x, head.x, 3.0);
  EXPECT_GT(head.y, centre.y - 60.0);
}

TEST_F(RendererTest, BlinkClosesTheEyesAndChangesNothingElse) {
  const Animation& a = animation("neutral");
  AnimationFrame f = a.frames[firstStrokeEndFrame(a)];
  f.blink = 0.0;
  const Image open = renderFlat(f);
  f.blink = 0.5;
  const Image half = renderFlat(f);
  f.blink = 1.0;
  const Image shut = renderFlat(f);
  const auto eye_pixels = [](const Image& img) {
    return findColour(img, flatColour(Material::EyeWhite)).count +
           findColour(img, flatColour(Material::Pupil)).count;
  };
  const int e0 = eye_pixels(open), e5 = eye_pixels(half), e1 = eye_pixels(shut);
  EXPECT_GT(e0, 40);
  EXPECT_LT(e5, e0);
  EXPECT_LT(e1, e5);
  EXPECT_LT(e1, 0.3 * e0) << "shut lids leave at most a thin line";
  // Nothing but the eyes changes: every changed pixel lies on the eyes' row, within the face.
  const Blob whites = findColour(open, flatColour(Material::EyeWhite));
  int changed = 0;
  for (int y = 0; y < open.height; ++y) {
    for (int x = 0; x < open.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * open.width + x) * 4;
      if (std::equal(&open.rgba[i], &open.rgba[i] + 4, &shut.rgba[i])) continue;
      ++changed;
      EXPECT_LE(std::abs(y + 0.5 - whites.centroid.y), 8.0) << x << "," << y;
      EXPECT_LE(std::abs(x + 0.5 - whites.centroid.x), 25.0) << x << "," << y;
      // Where an eye was, shut lids show the face's skin.
      if (isColour(open, x, y, flatColour(Material::EyeWhite))) {
        EXPECT_TRUE(isColour(shut, x, y, flatColour(Material::Skin)) ||
                    std::abs(y + 0.5 - whites.centroid.y) < 3.0)
            << x << "," << y;
      }
    }
  }
  EXPECT_GT(changed, 20);
}

TEST_F(RendererTest, SameFrameGivesIdenticalPixels) {
  const Animation& a = animation("spc+1");
  const std::size_t k = firstStrokeEndFrame(a);
  RenderOptions single = flatOptions();
  single.samples = 1;
  single.cache_static_layer = false;
  BodyRenderer single_direct(a.skeleton, single);
  for (BodyRenderer* r : {flat_.get(), lit_.get(), &single_direct}) {
    Image first, other, again;
    r->render(a.frames[k], 0.4, first);
    // A wider pose and another mouth in between: nothing of it may remain.
    r->render(armsSpreadFrame(a.skeleton), 0.9, other);
    r->render(a.frames[k], 0.4, again);
    EXPECT_GT(countDifferentPixels(first, other), 100);
    EXPECT_EQ(countDifferentPixels(first, again), 0);
    EXPECT_EQ(first.rgba, again.rgba);
  }
}

// Drawing every part every frame and the cached layers give the same pixels, over a whole
// animation whose trunk keeps still, then turns for some frames (every part drawn), stops in a
// new pose (the layers redrawn) and turns back, then keeps still while a shoulder rises, the
// eyes blink and the head moves in bursts (the trunk layer) and rests between them (the head
// layer); a single-sampled target too (no resolve), and after frames that reached further out
// (nothing of them may remain).
TEST(RendererLayerTest, CachedStaticLayerGivesTheSamePixelsAsDrawingEveryPart) {
  const Animation& a = animation("neutral");
  std::vector<AnimationFrame> frames = a.frames;
  const auto spine = static_cast<std::size_t>(a.skeleton.find("spine"));
  const auto head = static_cast<std::size_t>(a.skeleton.find("head"));
  ASSERT_GT(frames.size(), 60u);
  for (std::size_t k = 12; k < 40; ++k) {
    const double turn = k < 24   ? 0.01 * static_cast<double>(k - 11)
                        : k < 32 ? 0.12
                                 : 0.12 - 0.015 * static_cast<double>(k - 31);
    frames[k].euler[spine].y += turn;
    frames[k].euler[head].x -= 0.5 * turn;
  }
  frames.insert(frames.begin() + 45, armsSpreadFrame(a.skeleton));
  // Idle motion with the trunk still: the clavicles move and the eyes blink throughout, and the
  // head nods and turns in bursts (frames 40-46, 51, 55-57: the head layer is dropped, rebuilt
  // after a frame of rest, and used between them), so every switch between the head layer, the
  // trunk layer and direct drawing happens.
  const auto neck = static_cast<std::size_t>(a.skeleton.find("neck"));
  const auto r_clavicle = static_cast<std::size_t>(a.skeleton.find("r_clavicle"));
  for (std::size_t k = 40; k < frames.size(); ++k) {
    const double u = static_cast<double>(k);
    if (k < 47 || k == 51 || (k >= 55 && k < 58)) {
      frames[k].euler[head] += glm::dvec3(0.08 * std::sin(0.5 * u), 0.1 * std::sin(0.3 * u), 0.0);
      frames[k].euler[neck].x += 0.04 * std::sin(0.5 * u);
    }
    frames[k].euler[r_clavicle].z -= 0.03 * (1.0 + std::sin(0.2 * u));
    frames[k].blink = k % 7 < 3 ? 0.5 * static_cast<double>(k % 7) : 0.0;
  }
  for (const int samples : {4, 1}) {
    for (const bool flat : {false, true}) {
      SCOPED_TRACE(testing::Message() << "samples " << samples << (flat ? ", flat" : ", lit"));
      RenderOptions direct_options = flat ? flatOptions() : RenderOptions{};
      direct_options.samples = samples;
      direct_options.cache_static_layer = false;
      RenderOptions cached_options = direct_options;
      cached_options.cache_static_layer = true;
      BodyRenderer direct(a.skeleton, direct_options), cached(a.skeleton, cached_options);
      Image expected, got;
      int mismatched = 0;
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const double mouth = 0.5 + 0.5 * std::sin(0.7 * static_cast<double>(k));
        direct.render(frames[k], mouth, expected);
        cached.render(frames[k], mouth, got);
        if (got.rgba != expected.rgba) {
          ADD_FAILURE() << "frame " << k << ": " << countDifferentPixels(expected, got)
                        << " pixels differ";
          if (++mismatched == 3) return;
        }
      }
    }
  }
}

TEST_F(RendererTest, LitModeIsSmoothlyShadedAndFlatModeIsNot) {
  const Animation& a = animation("neutral");
  const AnimationFrame& f = a.frames[firstStrokeEndFrame(a)];
  Image lit;
  lit_->render(f, 0.0, lit);
  // The chest (between the shoulders, below the neck) takes many shades when lit, one when flat.
  const glm::dvec2 c = lit_->project({0.0, 1.32, 0.1});
  std::set<std::array<std::uint8_t, 3>> lit_shades, flat_shades;
  const Image flat = renderFlat(f);
  for (int y = static_cast<int>(c.y) - 15; y < static_cast<int>(c.y) + 15; ++y) {
    for (int x = static_cast<int>(c.x) - 40; x < static_cast<int>(c.x) + 40; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * lit.width + x) * 4;
      lit_shades.insert({lit.rgba[i], lit.rgba[i + 1], lit.rgba[i + 2]});
      flat_shades.insert({flat.rgba[i], flat.rgba[i + 1], flat.rgba[i + 2]});
    }
  }
  EXPECT_GT(lit_shades.size(), 8u);
  EXPECT_EQ(flat_shades.size(), 1u);
  EXPECT_EQ(*flat_shades.begin(), flatColour(Material::Shirt));
}

TEST_F(RendererTest, MultisamplingBlendsEdgesAndSingleSamplingDoesNot) {
  const Animation& a = animation("neutral");
  const AnimationFrame& f = a.frames[firstStrokeEndFrame(a)];
  std::set<Rgb> palette = {kFlatBackground};
  for (std::size_t m = 0; m < kMaterialCount; ++m)
    palette.insert(flatColour(static_cast<Material>(m)));
  const auto blended = [&](const Image& img) {
    int n = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
      n += palette.count({img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]}) == 0;
    }
    return n;
  };
  RenderOptions single = flatOptions();
  single.samples = 1;
  BodyRenderer aliased(a.skeleton, single);
  Image img1;
  aliased.render(f, 0.0, img1);
  EXPECT_EQ(blended(img1), 0);
  EXPECT_GT(blended(renderFlat(f)), 300);  // silhouette edges are blends at 4 samples
}

TEST_F(RendererTest, InvalidInputsThrowRenderError) {
  const synth::Skeleton& skel = animation("neutral").skeleton;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{0, 0},
                                                             {0, 480},
                                                             {640, 0},
                                                             {641, 480},
                                                             {640, 481},
                                                             {-640, 480},
                                                             {8194, 480},
                                                             {640, 8194}}) {
    EXPECT_EQ(subjectOf([&] { BodyRenderer r(skel, flatOptions(w, h)); }), "render option size")
        << w << "x" << h;
  }
  RenderOptions bad_samples = flatOptions(64, 64);
  bad_samples.samples = -1;
  EXPECT_EQ(subjectOf([&] { BodyRenderer r(skel, bad_samples); }), "render option samples");
  bad_samples.samples = 1 << 12;  // above any GL_MAX_SAMPLES
  EXPECT_EQ(subjectOf([&] { BodyRenderer r(skel, bad_samples); }), "render option samples");

  const AnimationFrame& f = animation("neutral").frames.at(0);
  Image img;
  EXPECT_EQ(subjectOf([&] { flat_->render(f, 1.5, img); }), "mouth opening");
  EXPECT_THROW(flat_->render(f, -0.1, img), RenderError);
  EXPECT_THROW(flat_->render(f, std::numeric_limits<double>::quiet_NaN(), img), RenderError);
  AnimationFrame short_frame = f;
  short_frame.euler.pop_back();
  EXPECT_EQ(subjectOf([&] { flat_->render(short_frame, 0.0, img); }), "animation frame");
  AnimationFrame nan_frame = f;
  nan_frame.euler[3].x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(flat_->render(nan_frame, 0.0, img), RenderError);
  for (const double blink : {-0.01, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    AnimationFrame bad_blink = f;
    bad_blink.blink = blink;
    EXPECT_EQ(subjectOf([&] { flat_->render(bad_blink, 0.0, img); }), "animation frame") << blink;
  }
  // Still usable afterwards.
  flat_->render(f, 0.0, img);
  EXPECT_EQ(img.width, 640);
}

TEST_F(RendererTest, DescribesItsContext) {
  const std::string d = flat_->glDescription();
  EXPECT_NE(d.find("OSMesa"), std::string::npos) << d;
  EXPECT_NE(d.find("Core Profile"), std::string::npos) << d;
  EXPECT_EQ(flat_->options().width, 640);
  EXPECT_TRUE(flat_->options().flat_colour);
}

}  // namespace
}  // namespace gesturelab::render

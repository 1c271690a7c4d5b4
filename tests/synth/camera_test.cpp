// The camera's projection (synth/camera.h) on its own: the camera axis lands on the image centre,
// the agent's left is on the image's right, up is up, nearer looks larger, and the framing box
// just fits every image size ("contain"). That BodyRenderer::project agrees with it is checked
// in tests/render/renderer_test.cpp.
#include "synth/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "synth/error.h"

namespace gesturelab::synth {
namespace {

const std::vector<std::pair<int, int>>& sizes() {
  static const std::vector<std::pair<int, int>> s = {
      {640, 480}, {1280, 720}, {480, 360}, {320, 320}, {200, 600}, {1920, 1080}, {17, 9}};
  return s;
}

TEST(CameraTest, TheCameraAxisProjectsOntoTheImageCentre) {
  for (const auto& [w, h] : sizes()) {
    for (double z : {-0.5, 0.0, 0.3, 1.5}) {
      const glm::dvec2 p = projectToPixels({0.0, kCameraHeight, z}, w, h);
      EXPECT_NEAR(p.x, 0.5 * w, 1e-9) << w << "x" << h << " z " << z;
      EXPECT_NEAR(p.y, 0.5 * h, 1e-9) << w << "x" << h << " z " << z;
    }
  }
}

TEST(CameraTest, LeftIsImageRightUpIsUpNearerIsLarger) {
  for (const auto& [w, h] : sizes()) {
    const glm::dvec2 c = projectToPixels({0.0, kCameraHeight, 0.0}, w, h);
    const glm::dvec2 left = projectToPixels({0.3, kCameraHeight, 0.0}, w, h);
    const glm::dvec2 up = projectToPixels({0.0, kCameraHeight + 0.3, 0.0}, w, h);
    EXPECT_GT(left.x, c.x) << w << "x" << h;  // +x world (the agent's left) -> image right
    EXPECT_NEAR(left.y, c.y, 1e-9);
    EXPECT_LT(up.y, c.y) << w << "x" << h;  // +y world -> image up (rows grow downwards)
    EXPECT_NEAR(up.x, c.x, 1e-9);
    // Square pixels: a lateral and a vertical offset of the same size look the same size.
    EXPECT_NEAR(left.x - c.x, c.y - up.y, 1e-9);
    // Nearer (+z) looks larger.
    EXPECT_GT(projectToPixels({0.3, kCameraHeight, 0.3}, w, h).x, left.x);
  }
}

TEST(CameraTest, TheFramingBoxJustFitsEveryImage) {
  for (const auto& [w, h] : sizes()) {
    const glm::dvec2 lo = projectToPixels({-kFrameHalfWidth, kFrameTop, 0.0}, w, h);
    const glm::dvec2 hi = projectToPixels({kFrameHalfWidth, kFrameBottom, 0.0}, w, h);
    // Inside the image...
    EXPECT_GE(lo.x, -1e-9);
    EXPECT_GE(lo.y, -1e-9);
    EXPECT_LE(hi.x, w + 1e-9);
    EXPECT_LE(hi.y, h + 1e-9);
    // ... and touching it on two opposite sides.
    const bool width_fills = std::abs(lo.x) < 1e-6 && std::abs(hi.x - w) < 1e-6;
    const bool height_fills = std::abs(lo.y) < 1e-6 && std::abs(hi.y - h) < 1e-6;
    EXPECT_TRUE(width_fills || height_fills) << w << "x" << h;
  }
}

TEST(CameraTest, PixelsScaleWithTheImageAtOneAspect) {
  for (const glm::dvec3 p : {glm::dvec3(0.2, 1.1, 0.1), glm::dvec3(-0.6, 1.8, -0.2)}) {
    const glm::dvec2 small = projectToPixels(p, 320, 240);
    const glm::dvec2 large = projectToPixels(p, 640, 480);
    EXPECT_NEAR(large.x, 2.0 * small.x, 1e-9);
    EXPECT_NEAR(large.y, 2.0 * small.y, 1e-9);
  }
}

TEST(CameraTest, ANonPositiveSizeIsAnError) {
  for (const auto& [w, h] : {std::pair{0, 480}, std::pair{640, 0}, std::pair{-2, 4}}) {
    EXPECT_THROW(projectToPixels({0.0, 1.4, 0.0}, w, h), SynthError) << w << "x" << h;
    EXPECT_THROW(cameraViewProjection(w, h), SynthError) << w << "x" << h;
  }
}

}  // namespace
}  // namespace gesturelab::synth

#include "synth/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/vec4.hpp>
#include <string>

#include "synth/error.h"

namespace gesturelab::synth {

namespace {

void checkSize(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw SynthError("camera: image size must be positive, got " + std::to_string(width) + "x" +
                     std::to_string(height));
  }
}

}  // namespace

glm::dmat4 cameraViewProjection(int width, int height) {
  checkSize(width, height);
  // Contain-fit (camera.h): the half height shown on the plane z = 0 is the box's half height or,
  // when the image is narrower than the box, the half width divided by the aspect.
  const double aspect = static_cast<double>(width) / height;
  const double half_h = std::max(0.5 * (kFrameTop - kFrameBottom), kFrameHalfWidth / aspect);
  const double fovy = 2.0 * std::atan(half_h / kCameraDistance);
  const glm::dvec3 eye(0.0, kCameraHeight, kCameraDistance);
  const glm::dmat4 view =
      glm::lookAt(eye, glm::dvec3(0.0, kCameraHeight, 0.0), glm::dvec3(0.0, 1.0, 0.0));
  return glm::perspective(fovy, aspect, kNearPlane, kFarPlane) * view;
}

glm::dvec2 projectToPixels(const glm::dvec3& world, int width, int height) {
  const glm::dvec4 clip = cameraViewProjection(width, height) * glm::dvec4(world, 1.0);
  // Normalised device coordinates -1 .. 1, then pixels with y flipped (row 0 at the top).
  const double x = clip.x / clip.w, y = clip.y / clip.w;
  return {(x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height};
}

}  // namespace gesturelab::synth

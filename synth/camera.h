// The one camera every GestureLab image is seen through (the renderer draws with it; the
// screen-space comparison of synth/compare.h measures with it), as pure functions: no GL here.
//
// Camera (world frame of docs/design.md: metres, +x the agent's left, +y up, +z towards the
// viewer): a perspective camera on the +z axis at (0, kCameraHeight, kCameraDistance) looking
// straight along -z (no tilt, no roll), i.e. the viewer faces the agent. Image x grows with world
// +x, so the agent's LEFT hand (+x) appears on the image's RIGHT and the agent's right hand (x < 0)
// on the image's left, as when facing a person. The vertical field of view is chosen so that the
// framing box — lateral |x| <= kFrameHalfWidth, height kFrameBottom .. kFrameTop, on the plane
// z = 0 — just fits the image ("contain"): at 4:3 the box's width fills the image and the height
// shown grows to 2 * kFrameHalfWidth / aspect; at wider aspects the box's height fills it. This
// keeps extreme-periphery gestures in frame: wrists up to ~0.75 m from the midline and up to
// ~1.9 m high, at up to ~0.3 m in front of the body (nearer points look larger). At 4:3 the
// image shows |x| <= 0.85 m and heights 0.76 .. 2.04 m on the plane z = 0 (vertical field of
// view 22.6 degrees); at 16:9, |x| <= 1.07 m and 0.80 .. 2.00 m.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gesturelab::synth {

inline constexpr double kFrameHalfWidth = 0.85;  // m, lateral half extent of the framing box
inline constexpr double kFrameBottom = 0.80;     // m
inline constexpr double kFrameTop = 2.00;        // m
inline constexpr double kCameraHeight = 0.5 * (kFrameBottom + kFrameTop);  // m, = box centre
inline constexpr double kCameraDistance = 3.2;               // m, from the plane z = 0
inline constexpr double kNearPlane = 0.5, kFarPlane = 10.0;  // m, from the camera

// World (metres) -> clip coordinates (OpenGL conventions: y up, depth -1 .. 1 from the near to
// the far plane) for a width x height image, the framing box contain-fitted as above. Throws
// SynthError unless width and height are positive.
glm::dmat4 cameraViewProjection(int width, int height);

// Pixel coordinates of a world point (metres) in a width x height image: x right, y down, origin
// at the image's top-left corner, pixel (i, j) covering [i, i+1) x [j, j+1) so that its centre is
// (i + 0.5, j + 0.5). Precondition: the point is in front of the camera (z < kCameraDistance);
// points outside the image get coordinates outside [0, width) x [0, height). Throws SynthError
// unless width and height are positive.
glm::dvec2 projectToPixels(const glm::dvec3& world, int width, int height);

}  // namespace gesturelab::synth

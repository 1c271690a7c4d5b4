// Offscreen body renderer: the mannequin of render/mesh.h posed by an animation frame, drawn with
// OpenGL 3.3 core through an OSMesa or EGL context (render/gl_context.h), multisampled, read back
// as an RGBA image.
//
// The camera is synth/camera.h's (a perspective camera facing the agent that contain-fits the
// framing box; the agent's left hand appears on the image's right): its constants are used here
// under their render:: names, and project() follows synth::projectToPixels's pixel convention.
#pragma once

#include <array>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <string>

#include "render/gl_context.h"
#include "render/image.h"
#include "render/limits.h"
#include "render/mesh.h"
#include "synth/animation.h"
#include "synth/camera.h"
#include "synth/skeleton.h"

namespace gesturelab::render {

// The camera's constants (synth/camera.h), under the names the render code has always used.
using synth::kCameraDistance;
using synth::kCameraHeight;
using synth::kFarPlane;
using synth::kFrameBottom;
using synth::kFrameHalfWidth;
using synth::kFrameTop;
using synth::kNearPlane;

struct RenderOptions {
  int width = 640, height = 480;  // px; even (yuv420 video), kMinImageSize .. kMaxImageSize
  int samples = 4;                // multisample count; 0 or 1 = no multisampling
  // Test mode: no lighting; every material one exact colour (flatColour), the background
  // kFlatBackground, and a marker sphere of its own colour at each wrist joint drawn over
  // everything, so tests can find the hands and wrists by colour. Interior pixels have exactly
  // these colours; with samples > 1 silhouette edges are blends.
  bool flat_colour = false;
  // Two cached layers: the trunk (the parts on the pelvis, spine and chest), and the trunk with
  // the head (neck, skull, hair, nose, brows), each drawn once and used while its joints do not
  // move. Each frame restores the best valid layer under the moving parts' screen rectangles
  // and draws only those over it: the mouth and eyes and the arms (shoulder caps to
  // fingertips), and the head too while it moves. The pixels are the same as drawing every part
  // every frame (false: what the tests compare against).
  bool cache_static_layer = true;
  // The GL context's backend. On llvmpipe (no GPU) OSMesa and EGL give the same pixels.
  GlBackend gl_backend = GlBackend::Auto;
};

using Rgb = std::array<std::uint8_t, 3>;
// The flat test mode's palette (all distinct, and distinct from the background).
Rgb flatColour(Material m);
inline constexpr Rgb kFlatBackground = {128, 128, 128};
// Lit mode background: neutral mid grey.
inline constexpr Rgb kLitBackground = {128, 128, 128};

// Creates and owns its GL context; all GL state lives inside the object (no globals). Use a
// BodyRenderer from one thread at a time (its context is current on the thread that created or
// last used it): to hand it to another thread, call releaseContext() on the first. Separate
// renderers on separate threads are independent. Static geometry is uploaded once at
// construction; a frame uploads only the joints' model matrices.
class BodyRenderer {
 public:
  // Throws RenderError for invalid options (size 0, odd, > kMaxImageSize; samples < 0 or above
  // GL_MAX_SAMPLES), an incomplete framebuffer, a shader that does not compile, a skeleton the
  // mannequin cannot be built for, or no context from options.gl_backend (render/gl_context.h).
  BodyRenderer(const synth::Skeleton& skeleton, const RenderOptions& options);
  ~BodyRenderer();
  BodyRenderer(const BodyRenderer&) = delete;
  BodyRenderer& operator=(const BodyRenderer&) = delete;

  // Poses the mannequin with forward kinematics of frame.euler (local ZXY Euler angles per
  // joint, synth/skeleton.h) and frame.root, opens the mouth by `mouth_open` (0 closed .. 1
  // fully open, e.g. the speech amplitude envelope), closes the eyelids by frame.blink (0 open
  // .. 1 shut) and draws it into `out`, which is resized to width x height (its buffer is
  // reused when it already has that size). Throws RenderError when frame.euler does not have
  // one entry per skeleton joint, a rotation or the root is not finite, mouth_open or
  // frame.blink is outside [0, 1] (or not finite), or GL reports an error.
  void render(const synth::AnimationFrame& frame, double mouth_open, Image& out);

  // Pixel coordinates of a world point (metres): x right, y down, origin at the image's top-left
  // corner, pixel (i, j) covering [i, i+1) x [j, j+1) so that its centre is (i + 0.5, j + 0.5).
  glm::dvec2 project(const glm::dvec3& world) const;

  // Unbinds the GL context from the calling thread, so that another thread may render next
  // (render() makes it current again wherever it is called; so does the destructor).
  void releaseContext();

  const RenderOptions& options() const;
  const Mannequin& mannequin() const;  // the geometry as built (triangle count etc.)
  std::string glDescription() const;   // the context's description (renderer, GL version)
  glm::dmat4 viewProjection() const;   // world -> clip (OpenGL conventions, y up)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gesturelab::render

// BodyRenderer::render: posing the slots, refreshing the cached layers and drawing a frame over
// the best of them, directly or layered, then the readback (renderer.cpp describes the design).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <span>
#include <string>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/renderer.h"
#include "render/renderer_impl.h"

namespace gesturelab::render {

namespace {

// The mouth's vertical scale at mouth_open = 0 (closed lips: a thin dark line).
constexpr double kMouthClosedScale = 0.2;
// The eyes' vertical scale at blink = 1 (shut lids: a thin line of the eye left).
constexpr double kEyeShutScale = 0.1;

// The bounding rectangle of a and b (an empty one adds nothing).
Rect unite(const Rect& a, const Rect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// Rest-pose world coordinates -> posed world coordinates for a joint at rest position `rest`,
// posed at `pos` with world rotation `rot`: x -> pos + rot (x - rest).
glm::dmat4 skinMatrix(const glm::dmat3& rot, const glm::dvec3& pos, const glm::dvec3& rest) {
  glm::dmat4 m(rot);
  m[3] = glm::dvec4(pos - rot * rest, 1.0);
  return m;
}

// Throws RenderError unless `frame` has one finite rotation per joint of a `joints`-joint
// skeleton and a finite root, and mouth_open and frame.blink are in [0, 1].
void validateFrame(const synth::AnimationFrame& frame, double mouth_open, std::size_t joints) {
  if (frame.euler.size() != joints) {
    throw RenderError("animation frame", "at t=" + std::to_string(frame.t) + " has " +
                                             std::to_string(frame.euler.size()) +
                                             " joint rotations, the skeleton has " +
                                             std::to_string(joints) + " joints");
  }
  if (!std::isfinite(mouth_open) || mouth_open < 0.0 || mouth_open > 1.0) {
    throw RenderError("mouth opening", std::to_string(mouth_open) + " is outside [0, 1]");
  }
  if (!std::isfinite(frame.blink) || frame.blink < 0.0 || frame.blink > 1.0) {
    throw RenderError("animation frame", "at t=" + std::to_string(frame.t) + " has blink " +
                                             std::to_string(frame.blink) + " outside [0, 1]");
  }
  const auto finite = [](const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  bool ok = finite(frame.root);
  for (const glm::dvec3& e : frame.euler) ok = ok && finite(e);
  if (!ok) {
    throw RenderError("animation frame", "at t=" + std::to_string(frame.t) +
                                             " has a non-finite root position or joint rotation");
  }
}

// Copies rectangle r (GL window coordinates) of the `what` buffers from framebuffer `from` to
// the same place in `to`. Blits (restore, resolve) run with the scissor test off: GL would clip
// them to it, and Mesa turns an unscissored blit between equal formats and sample counts (the
// restore) into a plain copy.
void blitRect(GLuint from, GLuint to, const Rect& r, GLbitfield what) {
  if (r.empty()) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
  glBlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, what, GL_NEAREST);
}

// Draws `count` indices from index `first` of the bound index buffer as triangles.
void drawRange(GLsizei first, GLsizei count) {
  if (count <= 0) return;
  glDrawElements(
      GL_TRIANGLES, count, GL_UNSIGNED_INT,
      reinterpret_cast<const void*>(static_cast<std::size_t>(first) * sizeof(std::uint32_t)));
}

// Merges two rectangles of regions[0, n) into their bounding rectangle wherever that covers no
// more pixels than the two do apart (their overlap counted twice, as restoring and resolving
// both would), until no such pair is left; returns the new count. Rectangles left overlapping
// are restored and resolved twice there, which gives the same pixels.
std::size_t mergeWhereCheaper(std::span<Rect> regions, std::size_t n) {
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < n && !merged; ++i) {
      for (std::size_t j = i + 1; j < n && !merged; ++j) {
        const Rect both = unite(regions[i], regions[j]);
        if (both.area() > regions[i].area() + regions[j].area()) continue;
        regions[i] = both;
        regions[j] = regions[--n];
        merged = true;
      }
    }
  }
  return n;
}

}  // namespace

// Poses the slots: forward kinematics of the frame into d.skin (rest-pose world -> posed world
// per joint), the mouth slot as the head's transform after a vertical scale about the mouth
// centre (rest world) by mouth_open, each eye's likewise about its pivot by the eyelid closure
// frame.blink (1 - blink (1 - kEyeShutScale)), and their single-precision copies in d.models.
void BodyRenderer::Impl::poseSlots(Impl& d, const synth::AnimationFrame& frame, double mouth_open) {
  const std::size_t joints = d.skeleton.joints.size();
  for (std::size_t j = 0; j < joints; ++j)
    d.pose.local[j] = synth::eulerZXYToMatrix(frame.euler[j]);
  d.pose.root = frame.root;
  const std::vector<glm::dvec3> pos = synth::forwardKinematics(d.skeleton, d.pose, &d.world_rot);
  for (std::size_t j = 0; j < joints; ++j)
    d.skin[j] = skinMatrix(d.world_rot[j], pos[j], d.rest[j]);
  const auto head = static_cast<std::size_t>(d.mannequin.head_joint);
  // The head's transform after a vertical scale by sy about `pivot` (head joint's rest frame).
  const auto squash = [&](const glm::vec3& pivot, double sy) {
    const glm::dvec3 c = d.rest[head] + glm::dvec3(pivot);
    return d.skin[head] * glm::translate(glm::dmat4(1.0), c) *
           glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, sy, 1.0)) *
           glm::translate(glm::dmat4(1.0), -c);
  };
  d.skin[joints + kMouthSlot] =
      squash(d.mannequin.mouth_centre, kMouthClosedScale + (1.0 - kMouthClosedScale) * mouth_open);
  for (int eye = 0; eye < 2; ++eye) {
    d.skin[joints + static_cast<std::size_t>(kEyeSlot[eye])] =
        squash(d.mannequin.eye_pivot[eye], 1.0 - frame.blink * (1.0 - kEyeShutScale));
  }
  for (std::size_t k = 0; k < d.skin.size(); ++k) d.models[k] = glm::mat4(d.skin[k]);
}

// Tracks one cached layer's pose and says whether this frame can use it, redrawing it first
// when needed. A layer is used while the pose of its slots equals the one it was drawn in; it is
// redrawn when that pose has changed and then stayed for a frame (the first frame counts as
// staying); while it keeps changing the layer is not used.
bool BodyRenderer::Impl::refreshCache(Impl& d, CachedLayer& cache) {
  cache.current.clear();
  for (const std::size_t slot : cache.slots) cache.current.push_back(d.models[slot]);
  bool usable = false;
  if (d.options.cache_static_layer) {
    if (cache.valid && cache.current == cache.pose) {
      usable = true;
    } else if (!d.have_previous || cache.current == cache.previous) {
      glDisable(GL_SCISSOR_TEST);
      glBindFramebuffer(GL_FRAMEBUFFER, cache.fbo.get());
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      drawRange(0, cache.count);
      cache.pose = cache.current;
      cache.valid = usable = true;
    }
  }
  std::swap(cache.previous, cache.current);
  return usable;
}

// The wrist markers, over everything (flat test mode only).
void BodyRenderer::Impl::drawMarkers(const Impl& d) {
  if (!d.options.flat_colour || d.marker_count == 0) return;
  glDisable(GL_DEPTH_TEST);
  drawRange(d.static_count + d.head_count + d.moving_count, d.marker_count);
  glEnable(GL_DEPTH_TEST);
}

// A layered frame on cached layer `which` into `work`, resolved into d.fbo: draws the parts not
// in the layer over it, after restoring the layer (colour and depth) under the rectangles of
// every movable part drawn now or last frame, each the union of where it is now and where it
// was, overlapping ones merged (after any other kind of frame: everywhere). A part in the layer
// now but drawn last frame needs its rectangles restored too: where it was then is in the
// target, where it is now in the layer.
void BodyRenderer::Impl::drawLayered(Impl& d, GLuint work, Cache which) {
  const Rect full{0, 0, d.options.width, d.options.height};
  const auto c = static_cast<std::size_t>(which);
  const CachedLayer& cache = d.caches[c];
  const Mode mode = which == Cache::Trunk ? Mode::LayeredTrunk : Mode::LayeredHead;
  const LayerSet drawn = static_cast<LayerSet>(kAllLayers & ~kCachedLayers[c]);
  const std::array<Rect, kRegions> bounds = d.regionBounds();
  std::array<Rect, kRegions> regions{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < kRegions; ++k) {
    if (((drawn | d.last_drawn) & bit(kRegionLayer[k])) == 0) continue;
    regions[n] = unite(bounds[k], d.last_bounds[k]);
    if (!regions[n].empty()) ++n;
  }
  if (d.last_mode != Mode::LayeredTrunk && d.last_mode != Mode::LayeredHead) {
    regions[0] = full;
    n = 1;
  }
  n = mergeWhereCheaper(regions, n);
  glDisable(GL_SCISSOR_TEST);
  for (std::size_t i = 0; i < n; ++i) {
    blitRect(cache.fbo.get(), work, regions[i], GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, work);
  const GLsizei body_count = d.static_count + d.head_count + d.moving_count;
  drawRange(cache.count, body_count - cache.count);
  drawMarkers(d);
  if (work != d.fbo.get()) {
    for (std::size_t i = 0; i < n; ++i)
      blitRect(work, d.fbo.get(), regions[i], GL_COLOR_BUFFER_BIT);
  }
  d.last_bounds = bounds;
  d.last_drawn = drawn;
  d.last_mode = mode;
}

// A direct frame into `work`, resolved into d.fbo: clears and draws everything inside the body's
// rectangle, now and last frame's; after a layered frame, everywhere (the target holds a
// layer, not the background).
void BodyRenderer::Impl::drawDirect(Impl& d, GLuint work) {
  const Rect full{0, 0, d.options.width, d.options.height};
  const Rect body = d.screenBounds(kAllLayers);
  const bool layered = d.last_mode == Mode::LayeredTrunk || d.last_mode == Mode::LayeredHead;
  const Rect r = layered ? full : unite(body, d.last_direct);
  glBindFramebuffer(GL_FRAMEBUFFER, work);
  glEnable(GL_SCISSOR_TEST);
  glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  drawRange(0, d.static_count + d.head_count + d.moving_count);
  drawMarkers(d);
  glDisable(GL_SCISSOR_TEST);
  if (work != d.fbo.get()) blitRect(work, d.fbo.get(), r, GL_COLOR_BUFFER_BIT);
  d.last_direct = body;
  d.last_mode = Mode::Direct;
}

void BodyRenderer::render(const synth::AnimationFrame& frame, double mouth_open, Image& out) {
  Impl& d = *impl_;
  validateFrame(frame, mouth_open, d.skeleton.joints.size());
  d.context->makeCurrent();
  Impl::poseSlots(d, frame, mouth_open);

  // Only screen rectangles that contain what moved are cleared or restored, drawn and resolved
  // (on llvmpipe every multisample pixel cleared, drawn or resolved costs).
  const int w = d.options.width, h = d.options.height;
  const GLuint work = d.samples > 1 ? d.ms_fbo.get() : d.fbo.get();
  glUseProgram(d.program.get());
  glBindVertexArray(d.vao.get());
  glUniformMatrix4fv(d.u_model, d.slot_count, GL_FALSE, glm::value_ptr(d.models[0]));
  glEnable(GL_DEPTH_TEST);
  // The head layer while the head is still, else the trunk layer, else everything directly.
  std::array<bool, kCaches> usable{};
  for (std::size_t c = 0; c < kCaches; ++c) usable[c] = Impl::refreshCache(d, d.caches[c]);
  d.have_previous = true;
  const auto head = static_cast<std::size_t>(Cache::Head);
  const auto trunk = static_cast<std::size_t>(Cache::Trunk);
  if (usable[head]) {
    Impl::drawLayered(d, work, Cache::Head);
  } else if (usable[trunk]) {
    Impl::drawLayered(d, work, Cache::Trunk);
  } else {
    Impl::drawDirect(d, work);
  }
  // Readback straight into the caller's image.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo.get());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  out.width = w;
  out.height = h;
  out.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
  checkGl("BodyRenderer::render");
}

}  // namespace gesturelab::render

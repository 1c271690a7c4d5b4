// What the body renderer's two files share (renderer.cpp: the GL objects, shaders, mesh upload
// and accessors; renderer_frame.cpp: posing and drawing a frame): BodyRenderer::Impl and the
// types it is made of. Internal to them; the renderer's design is described in renderer.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <utility>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "render/renderer.h"

namespace gesturelab::render {

namespace detail {

// Move-only owner of one GL object name; deleted with its deleter (the context must be current,
// which ~Impl ensures).
class GlName {
 public:
  using Deleter = void (*)(GLuint);
  GlName() = default;
  GlName(GLuint id, Deleter del) : id_(id), del_(del) {}
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)), del_(o.del_) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
      del_ = o.del_;
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;
  ~GlName() { reset(); }
  GLuint get() const { return id_; }
  void reset() {
    if (id_ != 0 && del_ != nullptr) del_(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
  Deleter del_ = nullptr;
};

// Throws RenderError (subject "OpenGL") naming `where` when GL has recorded an error.
void checkGl(const char* where);

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : static_cast<long>(x1 - x0) * (y1 - y0); }
};

// Which pass draws a part (see RenderOptions::cache_static_layer): the trunk is in both cached
// layers, the head in the head layer; the face's moving parts (mouth and eyes, whose slots
// change with speech and blinks) and the arms are drawn every frame. Moving parts are bounded in
// groups (Region) so that the rectangles restored and resolved per frame stay small: an arm's
// hangs beside the trunk, and an arm is bounded per segment, so that a bent arm's rectangles
// leave out the empty corner between its upper arm and its forearm.
enum class Layer : std::uint8_t { Static, Head, Face, RightArm, LeftArm };
using LayerSet = std::uint8_t;  // bit (1 << Layer)
constexpr LayerSet bit(Layer l) { return static_cast<LayerSet>(1u << static_cast<unsigned>(l)); }
constexpr LayerSet kAllLayers = bit(Layer::Static) | bit(Layer::Head) | bit(Layer::Face) |
                                bit(Layer::RightArm) | bit(Layer::LeftArm);
// The screen regions of the moving parts, each bounded on its own: the head, the face, and per
// arm the upper arm (clavicle, shoulder cap, upper arm), the forearm and the hand (wrist to
// fingertips).
enum class Region : std::uint8_t {
  Head,
  Face,
  RightUpperArm,
  RightForearm,
  RightHand,
  LeftUpperArm,
  LeftForearm,
  LeftHand
};
constexpr std::size_t kRegions = 8;
// The layer whose parts each region bounds.
constexpr std::array<Layer, kRegions> kRegionLayer = {
    Layer::Head,     Layer::Face,    Layer::RightArm, Layer::RightArm,
    Layer::RightArm, Layer::LeftArm, Layer::LeftArm,  Layer::LeftArm};
// The cached layers: which parts each holds; the others are drawn over it per frame.
enum class Cache : std::uint8_t { Trunk, Head };
constexpr std::size_t kCaches = 2;
constexpr std::array<LayerSet, kCaches> kCachedLayers = {bit(Layer::Static),
                                                         bit(Layer::Static) | bit(Layer::Head)};

// Positions are in rest-pose world coordinates; slot k's matrix maps them to posed world
// coordinates (see skinMatrix).
struct GpuVertex {
  float position[3];
  float normal[3];
  std::uint8_t slot_a, slot_b;
  std::uint8_t material;
  std::uint8_t weight_b;  // 0..255 = 0..1
};
static_assert(sizeof(GpuVertex) == 28);

}  // namespace detail

// The renderer's files use these names as they would their own anonymous namespace's.
using namespace detail;  // NOLINT(google-build-using-namespace)

struct BodyRenderer::Impl {
  // Declaration order matters: the context outlives every GL object below (members are
  // destroyed in reverse order, and ~Impl makes the context current first).
  std::unique_ptr<GlContext> context;
  GlName program, vao, vbo, ibo;
  GlName ms_fbo, ms_colour, ms_depth;  // multisample target (when samples > 1)
  GlName fbo, colour, depth;           // single-sample target: resolve / readback
  // A cached layer (work-target format) and what it was drawn in.
  struct CachedLayer {
    GlName fbo, colour, depth;
    std::vector<std::size_t> slots;  // the slots its parts reference
    GLsizei count = 0;               // its parts: indices [0, count)
    bool valid = false;              // fbo holds the layer posed by `pose`
    // Per slot: the layer's pose, the previous frame's, and this frame's (scratch, swapped with
    // the previous one at the end of a frame so that no frame allocates).
    std::vector<glm::mat4> pose, previous, current;
  };
  std::array<CachedLayer, kCaches> caches;

  synth::Skeleton skeleton;
  RenderOptions options;
  Mannequin mannequin;
  int samples = 1;
  // Indices: the trunk's parts, the head's, then the face's and the arms' (together: the body),
  // then the wrist markers.
  GLsizei static_count = 0, head_count = 0, moving_count = 0, marker_count = 0;
  GLint u_model = -1;
  int slot_count = 0;  // joints + the mouth + the two eyes (kMouthSlot, kEyeSlot)
  glm::dmat4 view_proj{1.0};
  struct PartBox {
    std::vector<std::size_t> slots;  // every slot its vertices reference
    glm::dvec3 lo, hi;               // bounding box, rest-pose world coordinates
    Layer layer = Layer::Static;
    Region region = Region::Head;  // the region it is bounded in (parts of a moving layer)
  };
  std::vector<PartBox> part_boxes;

  // What the single-sample target holds outside the rectangles drawn last: the background
  // (after a direct frame: last_direct) or a resolved cached layer (after a layered frame on
  // that layer: last_bounds, last_drawn). Each frame restores and resolves at least the union
  // of what it draws now and what the previous frame drew.
  enum class Mode { None, Direct, LayeredTrunk, LayeredHead } last_mode = Mode::None;
  Rect last_direct;
  std::array<Rect, kRegions> last_bounds;  // per Region
  LayerSet last_drawn = 0;                 // the layers a layered frame drew over its cached layer
  bool have_previous = false;
  std::vector<glm::dvec3> rest;  // rest-pose world position per joint

  // The pixel rectangle [x0, x1) x [y0, y1) (GL window coordinates, which with the mirrored
  // projection are image coordinates) that contains every part: the projected corners of each
  // part's posed bounding box, plus 2 px for antialiasing and rounding.
  // A linear blend of two slots' transforms stays within the convex hull of both transformed
  // boxes, and a projection (in front of the camera) keeps convex hulls.
  // Only parts whose layer is in `layers` count; no part: an empty rectangle.
  Rect screenBounds(LayerSet layers) const {
    Extent e;
    for (const PartBox& b : part_boxes) {
      if ((layers & bit(b.layer)) != 0) extend(e, b);
    }
    return toRect(e);
  }

  // screenBounds of each region's parts (as screenBounds; an empty region: an empty rectangle).
  std::array<Rect, kRegions> regionBounds() const {
    std::array<Extent, kRegions> e{};
    for (const PartBox& b : part_boxes) {
      if (b.layer != Layer::Static) extend(e[static_cast<std::size_t>(b.region)], b);
    }
    std::array<Rect, kRegions> r{};
    for (std::size_t k = 0; k < kRegions; ++k) r[k] = toRect(e[k]);
    return r;
  }

  // Window-coordinate extremes of projected corners; `whole`: a corner was at or behind the
  // near plane (the rectangle is then the whole image).
  struct Extent {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    bool whole = false;
  };
  void extend(Extent& e, const PartBox& b) const {
    const int w = options.width, h = options.height;
    for (const std::size_t slot : b.slots) {
      const glm::dmat4 m = view_proj * skin[slot];
      for (int c = 0; c < 8; ++c) {
        const glm::dvec4 corner((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y,
                                (c & 4) ? b.hi.z : b.lo.z, 1.0);
        const glm::dvec4 clip = m * corner;
        if (clip.w <= kNearPlane) {
          e.whole = true;
          return;
        }
        const double cx = (clip.x / clip.w + 1.0) * 0.5 * w;
        const double cy = (1.0 - clip.y / clip.w) * 0.5 * h;
        e.x0 = std::min(e.x0, cx);
        e.x1 = std::max(e.x1, cx);
        e.y0 = std::min(e.y0, cy);
        e.y1 = std::max(e.y1, cy);
      }
    }
  }
  Rect toRect(const Extent& e) const {
    const int w = options.width, h = options.height;
    if (e.whole) return {0, 0, w, h};
    if (e.x1 < e.x0) return {};
    Rect r;
    r.x0 = std::clamp(static_cast<int>(std::floor(e.x0)) - 2, 0, w);
    r.y0 = std::clamp(static_cast<int>(std::floor(e.y0)) - 2, 0, h);
    r.x1 = std::clamp(static_cast<int>(std::ceil(e.x1)) + 2, r.x0, w);
    r.y1 = std::clamp(static_cast<int>(std::ceil(e.y1)) + 2, r.y0, h);
    return r;
  }

  // Per-frame scratch, reused.
  synth::Pose pose;
  std::vector<glm::dmat3> world_rot;
  std::vector<glm::dmat4> skin;   // per slot, double precision (bounds)
  std::vector<glm::mat4> models;  // per slot, uploaded

  // The constructor's steps, in this order (see their definitions).
  static void createContext(Impl& d);
  static void buildProgram(Impl& d);
  static void setCameraAndPalette(Impl& d);
  static void buildGeometry(Impl& d);
  static void uploadGeometry(Impl& d, const std::vector<GpuVertex>& vertices,
                             const std::vector<std::uint32_t>& body_idx);
  static void createTargets(Impl& d);
  static void setFixedState(Impl& d);

  // render()'s steps (see their definitions).
  static void poseSlots(Impl& d, const synth::AnimationFrame& frame, double mouth_open);
  // The extra slots after the joints' (slot index = joint count + these).
  static constexpr int kMouthSlot = 0, kEyeSlot[2] = {1, 2}, kExtraSlots = 3;
  static bool refreshCache(Impl& d, CachedLayer& cache);
  static void drawMarkers(const Impl& d);
  static void drawLayered(Impl& d, GLuint work, Cache which);
  static void drawDirect(Impl& d, GLuint work);

  ~Impl() {
    if (context) {
      try {
        context->makeCurrent();
      } catch (const RenderError&) {
        // Nothing sensible to do in a destructor; the objects die with the context.
      }
    }
  }
};

}  // namespace gesturelab::render

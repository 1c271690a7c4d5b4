// BodyRenderer: OpenGL 3.3 core. One interleaved vertex buffer, uploaded once, holds every part
// of the mannequin in rest-pose world coordinates, with two slots per vertex (which skinning
// matrices; rigid parts use one twice) and a material (which palette entry). A frame uploads the
// slots' matrices (one uniform array: one per joint plus the mouth and the two eyes) and draws
// the body, and in the flat test mode the wrist markers without depth test.
// Rendering goes to a multisample FBO, is blit-resolved into a single-sample FBO and read back
// with glReadPixels straight into the caller's image. Two cached layers (colour and depth) hold
// what does not move: the trunk (pelvis, spine and chest parts), and the trunk with the head
// (neck, skull, hair, nose, brows). Each is drawn once and used while its parts keep the pose
// it was drawn in. A frame copies the best valid layer back under the screen rectangles of what
// moves — the face's moving parts (mouth, eyes), the head too when it moves (a nod), and each
// arm (shoulder cap to fingertips) — this frame's and the last, draws those parts over it and
// resolves only those rectangles. Idle motion nods the head on pitch accents and moves the
// clavicles, but never the trunk (docs/design.md "Idle motion"), so the head layer serves every
// frame between nods. Index order is trunk, head, face, arms, markers, so every way draws the
// same triangles in the same order (the same pixels). The projection is mirrored vertically
// (and the front-face winding with it) so that GL's bottom-up rows come back with row 0 at the
// image top, with no copy.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/gl_context.h"

namespace gesturelab::render {

namespace {

// Lit palette, linear 0..1 (muted; hands lit as skin).
constexpr std::array<std::array<float, 3>, kMaterialCount> kLitPalette = {{
    {0.86f, 0.69f, 0.57f},  // Skin
    {0.30f, 0.39f, 0.54f},  // Shirt: slate blue
    {0.42f, 0.55f, 0.50f},  // Sleeve: muted sage
    {0.22f, 0.22f, 0.25f},  // Trousers: charcoal
    {0.24f, 0.17f, 0.12f},  // Hair: dark brown
    {0.94f, 0.94f, 0.91f},  // EyeWhite
    {0.08f, 0.07f, 0.07f},  // Pupil
    {0.42f, 0.10f, 0.11f},  // Mouth
    {0.86f, 0.69f, 0.57f},  // HandRight
    {0.86f, 0.69f, 0.57f},  // HandLeft
    {1.0f, 1.0f, 0.0f},     // MarkerRight (flat mode only)
    {0.0f, 1.0f, 1.0f},     // MarkerLeft
}};

constexpr std::array<Rgb, kMaterialCount> kFlatPalette = {{
    {200, 150, 120},  // Skin
    {40, 60, 160},    // Shirt
    {40, 160, 60},    // Sleeve
    {70, 70, 70},     // Trousers
    {100, 60, 20},    // Hair
    {255, 255, 255},  // EyeWhite
    {0, 0, 0},        // Pupil
    {160, 0, 0},      // Mouth
    {255, 0, 0},      // HandRight
    {0, 0, 255},      // HandLeft
    {255, 255, 0},    // MarkerRight
    {0, 255, 255},    // MarkerLeft
}};

// The mouth's vertical scale at mouth_open = 0 (closed lips: a thin dark line).
constexpr double kMouthClosedScale = 0.2;
// The eyes' vertical scale at blink = 1 (shut lids: a thin line of the eye left).
constexpr double kEyeShutScale = 0.1;

const char* kVertexShader = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec2 a_slots;
layout(location = 3) in uint a_material;
layout(location = 4) in float a_weight;
uniform mat4 u_model[SLOTS];
uniform mat4 u_view_proj;
uniform vec3 u_palette[MATERIALS];
out vec3 v_normal;
flat out vec3 v_albedo;
void main() {
  // Linear blend skinning of two slots (rigid parts: both slots the same, weight 0).
  mat4 m = u_model[a_slots.x] * (1.0 - a_weight) + u_model[a_slots.y] * a_weight;
  v_normal = mat3(m) * a_normal;
  v_albedo = u_palette[a_material];
  gl_Position = u_view_proj * (m * vec4(a_position, 1.0));
}
)";

// Lambert with a key light (upper left, seen from the camera) and a weaker fill, plus ambient;
// world-space light directions (towards the lights).
const char* kFragmentShader = R"(
in vec3 v_normal;
flat in vec3 v_albedo;
uniform int u_lit;
out vec4 o_colour;
void main() {
  if (u_lit == 0) { o_colour = vec4(v_albedo, 1.0); return; }
  vec3 n = normalize(v_normal);
  const vec3 key = normalize(vec3(-0.45, 0.60, 0.75));
  const vec3 fill = normalize(vec3(0.70, 0.10, 0.55));
  float light = 0.30 + 0.06 * n.y + 0.62 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, fill), 0.0);
  o_colour = vec4(min(v_albedo * light, vec3(1.0)), 1.0);
}
)";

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

GlName makeBuffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return {id, [](GLuint n) { glDeleteBuffers(1, &n); }};
}
GlName makeVertexArray() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return {id, [](GLuint n) { glDeleteVertexArrays(1, &n); }};
}
GlName makeFramebuffer() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  return {id, [](GLuint n) { glDeleteFramebuffers(1, &n); }};
}
GlName makeRenderbuffer() {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  return {id, [](GLuint n) { glDeleteRenderbuffers(1, &n); }};
}
GlName makeShader(GLenum type) {
  return {glCreateShader(type), [](GLuint n) { glDeleteShader(n); }};
}
GlName makeProgram() {
  return {glCreateProgram(), [](GLuint n) { glDeleteProgram(n); }};
}

// Throws RenderError (subject "OpenGL") naming `where` when GL has recorded an error.
void checkGl(const char* where) {
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "%04x", static_cast<unsigned>(err));
    throw RenderError("OpenGL", std::string("error 0x") + code + " in " + where);
  }
}

GlName compileShader(GLenum type, const std::string& source, const char* what) {
  GlName shader = makeShader(type);
  const char* src = source.c_str();
  glShaderSource(shader.get(), 1, &src, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetShaderiv(shader.get(), GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
    glGetShaderInfoLog(shader.get(), len, nullptr, log.data());
    throw RenderError("shader", std::string("cannot compile the ") + what + " shader: " + log);
  }
  return shader;
}

// A renderbuffer of `format`, multisampled when samples > 1.
GlName makeStorage(GLenum format, int samples, int width, int height) {
  GlName rb = makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, rb.get());
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  }
  return rb;
}

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : static_cast<long>(x1 - x0) * (y1 - y0); }
};

// The bounding rectangle of a and b (an empty one adds nothing).
Rect unite(const Rect& a, const Rect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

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

// Rest-pose world coordinates -> posed world coordinates for a joint at rest position `rest`,
// posed at `pos` with world rotation `rot`: x -> pos + rot (x - rest).
glm::dmat4 skinMatrix(const glm::dmat3& rot, const glm::dvec3& pos, const glm::dvec3& rest) {
  glm::dmat4 m(rot);
  m[3] = glm::dvec4(pos - rot * rest, 1.0);
  return m;
}

// The layer of each joint: the head is the neck joint and everything below it, the arms the
// clavicles and everything below them (parents come before children); every other joint (the
// trunk: pelvis, spine, chest) is static.
std::vector<Layer> jointLayers(const synth::Skeleton& skeleton) {
  const int joints = static_cast<int>(skeleton.joints.size());
  std::vector<Layer> layer_of(static_cast<std::size_t>(joints), Layer::Static);
  for (int j = 0; j < joints; ++j) {
    const synth::Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    Layer& l = layer_of[static_cast<std::size_t>(j)];
    if (joint.name == "neck")
      l = Layer::Head;
    else if (joint.name == "r_clavicle")
      l = Layer::RightArm;
    else if (joint.name == "l_clavicle")
      l = Layer::LeftArm;
    else if (joint.parent >= 0)
      l = layer_of[static_cast<std::size_t>(joint.parent)];
  }
  return layer_of;
}

// The region that bounds a part of moving layer `layer` on `joint`: an arm's part is in the
// hand's region from the wrist down, the forearm's on the elbow, else the upper arm's.
Region regionOf(const synth::Skeleton& skeleton, int joint, Layer layer) {
  if (layer == Layer::Head) return Region::Head;
  if (layer == Layer::Face) return Region::Face;
  const bool right = layer == Layer::RightArm;
  const auto endsWith = [](const std::string& name, std::string_view suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  for (int j = joint; j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent) {
    const std::string& name = skeleton.joints[static_cast<std::size_t>(j)].name;
    if (endsWith(name, "_wrist")) return right ? Region::RightHand : Region::LeftHand;
    if (endsWith(name, "_elbow")) return right ? Region::RightForearm : Region::LeftForearm;
  }
  return right ? Region::RightUpperArm : Region::LeftUpperArm;
}

// The smallest even image size (the renderer's frames have even sides, for yuv420 video).
constexpr int kMinEvenImageSize = kMinImageSize + kMinImageSize % 2;

void validateOptions(const RenderOptions& o) {
  const auto bad = [](int v) { return v < kMinImageSize || v > kMaxImageSize || v % 2 != 0; };
  if (bad(o.width) || bad(o.height)) {
    throw RenderError("render option size",
                      std::to_string(o.width) + "x" + std::to_string(o.height) +
                          " is invalid: width and height must be even and in " +
                          std::to_string(kMinEvenImageSize) + ".." + std::to_string(kMaxImageSize));
  }
  if (o.samples < kMinSamples) {
    throw RenderError("render option samples",
                      std::to_string(o.samples) + " must be >= " + std::to_string(kMinSamples));
  }
}

}  // namespace

Rgb flatColour(Material m) { return kFlatPalette[static_cast<std::size_t>(m)]; }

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

// Context and limits: creates the GL context and checks the options and the skeleton against
// the implementation's limits (GL_MAX_SAMPLES, GL_MAX_VERTEX_UNIFORM_COMPONENTS); sets samples.
void BodyRenderer::Impl::createContext(Impl& d) {
  const RenderOptions& options = d.options;
  // The default framebuffer is unused (everything is drawn into FBOs): keep it tiny.
  d.context = createGlContext(options.gl_backend, 2, 2);
  d.context->makeCurrent();

  GLint max_samples = 0, max_uniforms = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  glGetIntegerv(GL_MAX_VERTEX_UNIFORM_COMPONENTS, &max_uniforms);
  if (options.samples > max_samples) {
    throw RenderError("render option samples",
                      std::to_string(options.samples) +
                          " exceed GL_MAX_SAMPLES = " + std::to_string(max_samples));
  }
  d.samples = options.samples > 1 ? options.samples : 1;
  if ((d.slot_count + 1) * 16 + 3 * static_cast<int>(kMaterialCount) > max_uniforms) {
    throw RenderError("skeleton", "too many joints for GL_MAX_VERTEX_UNIFORM_COMPONENTS = " +
                                      std::to_string(max_uniforms));
  }
}

// Shaders: compiles the vertex and fragment shaders for d.slot_count slots and links d.program,
// which is left in use; sets d.u_model.
void BodyRenderer::Impl::buildProgram(Impl& d) {
  const std::string header = "#version 330 core\n#define SLOTS " + std::to_string(d.slot_count) +
                             "\n#define MATERIALS " + std::to_string(kMaterialCount) + "\n";
  GlName vs = compileShader(GL_VERTEX_SHADER, header + kVertexShader, "vertex");
  GlName fs = compileShader(GL_FRAGMENT_SHADER, header + kFragmentShader, "fragment");
  d.program = makeProgram();
  glAttachShader(d.program.get(), vs.get());
  glAttachShader(d.program.get(), fs.get());
  glLinkProgram(d.program.get());
  GLint linked = GL_FALSE;
  glGetProgramiv(d.program.get(), GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(d.program.get(), GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
    glGetProgramInfoLog(d.program.get(), len, nullptr, log.data());
    throw RenderError("shader", "cannot link the body shader program: " + log);
  }
  glDetachShader(d.program.get(), vs.get());
  glDetachShader(d.program.get(), fs.get());
  glUseProgram(d.program.get());
  d.u_model = glGetUniformLocation(d.program.get(), "u_model");
}

// Camera and palette uniforms: sets d.view_proj (world -> clip, unmirrored) to synth/camera.h's
// camera, which contain-fits the framing box on the plane z = 0 (options.width and .height are
// already validated), and uploads its y-mirrored copy and the palette.
void BodyRenderer::Impl::setCameraAndPalette(Impl& d) {
  const RenderOptions& options = d.options;
  d.view_proj = synth::cameraViewProjection(options.width, options.height);
  // GL row 0 is the bottom; mirror y so that glReadPixels returns the top row first.
  const glm::mat4 gpu_view_proj =
      glm::mat4(glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, -1.0, 1.0)) * d.view_proj);
  glUniformMatrix4fv(glGetUniformLocation(d.program.get(), "u_view_proj"), 1, GL_FALSE,
                     glm::value_ptr(gpu_view_proj));
  std::vector<float> palette;
  for (std::size_t m = 0; m < kMaterialCount; ++m) {
    for (int c = 0; c < 3; ++c) {
      palette.push_back(options.flat_colour ? kFlatPalette[m][static_cast<std::size_t>(c)] / 255.0f
                                            : kLitPalette[m][static_cast<std::size_t>(c)]);
    }
  }
  glUniform3fv(glGetUniformLocation(d.program.get(), "u_palette"),
               static_cast<GLsizei>(kMaterialCount), palette.data());
  glUniform1i(glGetUniformLocation(d.program.get(), "u_lit"), options.flat_colour ? 0 : 1);
}

// Mesh upload: builds the vertices of every mannequin part in rest-pose world coordinates with
// their slots and materials, the parts' bounding boxes and layers, the cached layers' slots and
// index counts, and the index order (trunk, head, face and arms, markers); checks the skinning's
// joint indices; uploads them.
void BodyRenderer::Impl::buildGeometry(Impl& d) {
  const synth::Skeleton& skeleton = d.skeleton;
  const int joints = static_cast<int>(skeleton.joints.size());
  d.rest = synth::forwardKinematics(skeleton, synth::restPose(skeleton));
  std::vector<GpuVertex> vertices;
  std::vector<std::uint32_t> static_idx, head_idx, moving_idx, marker_idx;
  const auto toSlot = [&](int joint) { return static_cast<std::uint8_t>(joint); };
  const std::vector<Layer> layer_of = jointLayers(skeleton);
  for (const PartMesh& part : d.mannequin.parts) {
    if (part.positions.empty()) continue;
    const auto base = static_cast<std::uint32_t>(vertices.size());
    const glm::dvec3 origin = d.rest[static_cast<std::size_t>(part.joint)];
    Impl::PartBox box{{}, glm::dvec3(1e9), glm::dvec3(-1e9)};
    const auto reference = [&box](std::size_t slot) {
      if (std::find(box.slots.begin(), box.slots.end(), slot) == box.slots.end()) {
        box.slots.push_back(slot);
      }
    };
    for (std::size_t i = 0; i < part.positions.size(); ++i) {
      const glm::dvec3 p = origin + glm::dvec3(part.positions[i]);
      GpuVertex v{};
      for (int c = 0; c < 3; ++c) {
        v.position[c] = static_cast<float>(p[c]);
        v.normal[c] = part.normals[i][c];
      }
      if (part.attachment == Attachment::Mouth) {
        v.slot_a = v.slot_b = static_cast<std::uint8_t>(joints + kMouthSlot);
      } else if (part.attachment == Attachment::RightEye ||
                 part.attachment == Attachment::LeftEye) {
        const int eye = part.attachment == Attachment::RightEye ? 0 : 1;
        v.slot_a = v.slot_b = static_cast<std::uint8_t>(joints + kEyeSlot[eye]);
      } else if (!part.skin.empty()) {
        const SkinWeight& sw = part.skin[i];
        v.slot_a = toSlot(sw.joint_a);
        v.slot_b = toSlot(sw.joint_b);
        v.weight_b =
            static_cast<std::uint8_t>(std::lround(std::clamp(sw.weight_b, 0.0f, 1.0f) * 255));
      } else {
        v.slot_a = v.slot_b = toSlot(part.joint);
      }
      v.material = static_cast<std::uint8_t>(part.material);
      vertices.push_back(v);
      box.lo = glm::min(box.lo, p);
      box.hi = glm::max(box.hi, p);
      reference(v.slot_a);
      if (v.weight_b > 0) reference(v.slot_b);
    }
    if (part.attachment == Attachment::Mouth || part.attachment == Attachment::RightEye ||
        part.attachment == Attachment::LeftEye) {
      box.layer = Layer::Face;
    } else {
      box.layer = Layer::Static;
      for (const std::size_t slot : box.slots) {
        if (layer_of[slot] != Layer::Static) box.layer = layer_of[slot];
      }
    }
    if (box.layer != Layer::Static) box.region = regionOf(skeleton, part.joint, box.layer);
    for (std::size_t c = 0; c < kCaches; ++c) {
      if ((kCachedLayers[c] & bit(box.layer)) == 0) continue;
      std::vector<std::size_t>& slots = d.caches[c].slots;
      for (const std::size_t slot : box.slots) {
        if (std::find(slots.begin(), slots.end(), slot) == slots.end()) slots.push_back(slot);
      }
    }
    auto& idx = part.attachment == Attachment::WristMarker ? marker_idx
                : box.layer == Layer::Static               ? static_idx
                : box.layer == Layer::Head                 ? head_idx
                                                           : moving_idx;
    for (std::uint32_t i : part.indices) idx.push_back(base + i);
    d.part_boxes.push_back(std::move(box));
  }
  for (const PartMesh& part : d.mannequin.parts) {
    for (const SkinWeight& sw : part.skin) {
      if (sw.joint_a < 0 || sw.joint_a >= joints || sw.joint_b < 0 || sw.joint_b >= joints) {
        throw RenderError("mannequin",
                          "part '" + part.name + "' is skinned to a joint out of range");
      }
    }
  }
  d.static_count = static_cast<GLsizei>(static_idx.size());
  d.head_count = static_cast<GLsizei>(head_idx.size());
  d.moving_count = static_cast<GLsizei>(moving_idx.size());
  d.marker_count = static_cast<GLsizei>(marker_idx.size());
  d.caches[static_cast<std::size_t>(Cache::Trunk)].count = d.static_count;
  d.caches[static_cast<std::size_t>(Cache::Head)].count = d.static_count + d.head_count;
  std::vector<std::uint32_t> body_idx = std::move(static_idx);
  body_idx.insert(body_idx.end(), head_idx.begin(), head_idx.end());
  body_idx.insert(body_idx.end(), moving_idx.begin(), moving_idx.end());
  body_idx.insert(body_idx.end(), marker_idx.begin(), marker_idx.end());
  uploadGeometry(d, vertices, body_idx);
}

// Uploads the vertex and index buffers into a new d.vao / d.vbo / d.ibo and describes the vertex
// layout (GpuVertex) to the shaders.
void BodyRenderer::Impl::uploadGeometry(Impl& d, const std::vector<GpuVertex>& vertices,
                                        const std::vector<std::uint32_t>& body_idx) {
  d.vao = makeVertexArray();
  glBindVertexArray(d.vao.get());
  d.vbo = makeBuffer();
  glBindBuffer(GL_ARRAY_BUFFER, d.vbo.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(GpuVertex)),
               vertices.data(), GL_STATIC_DRAW);
  d.ibo = makeBuffer();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.ibo.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(body_idx.size() * sizeof(std::uint32_t)), body_idx.data(),
               GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(GpuVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offsetof(GpuVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offsetof(GpuVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 2, GL_UNSIGNED_BYTE, stride,
                         reinterpret_cast<const void*>(offsetof(GpuVertex, slot_a)));
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 1, GL_UNSIGNED_BYTE, stride,
                         reinterpret_cast<const void*>(offsetof(GpuVertex, material)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                        reinterpret_cast<const void*>(offsetof(GpuVertex, weight_b)));
}

// Framebuffers, all width x height: the single-sample resolve/readback target, the multisample
// work target when samples > 1, and the cached layers' when the options ask for them.
void BodyRenderer::Impl::createTargets(Impl& d) {
  const RenderOptions& options = d.options;
  const int w = options.width, h = options.height;
  auto attach = [](GLuint fbo, const GlName& colour, const GlName& depth) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.get());
    if (depth.get() != 0) {
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.get());
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("framebuffer", "incomplete (status " + std::to_string(status) + ")");
    }
  };
  d.fbo = makeFramebuffer();
  d.colour = makeStorage(GL_RGBA8, 1, w, h);
  if (d.samples > 1) {
    attach(d.fbo.get(), d.colour, GlName());
    d.ms_fbo = makeFramebuffer();
    d.ms_colour = makeStorage(GL_RGBA8, d.samples, w, h);
    d.ms_depth = makeStorage(GL_DEPTH_COMPONENT24, d.samples, w, h);
    attach(d.ms_fbo.get(), d.ms_colour, d.ms_depth);
  } else {
    d.depth = makeStorage(GL_DEPTH_COMPONENT24, 1, w, h);
    attach(d.fbo.get(), d.colour, d.depth);
  }
  if (options.cache_static_layer) {
    for (CachedLayer& cache : d.caches) {
      cache.fbo = makeFramebuffer();
      cache.colour = makeStorage(GL_RGBA8, d.samples, w, h);
      cache.depth = makeStorage(GL_DEPTH_COMPONENT24, d.samples, w, h);
      attach(cache.fbo.get(), cache.colour, cache.depth);
    }
  }
}

// Fixed GL state (the context is ours alone): viewport, culling for the mirrored projection,
// depth test, multisampling, the background clear colour; clears the resolve target.
void BodyRenderer::Impl::setFixedState(Impl& d) {
  const RenderOptions& options = d.options;
  const int w = options.width, h = options.height;
  glViewport(0, 0, w, h);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CW);  // the y-mirrored projection turns counter-clockwise into clockwise
  glDepthFunc(GL_LESS);
  if (d.samples > 1) glEnable(GL_MULTISAMPLE);
  const Rgb bg = options.flat_colour ? kFlatBackground : kLitBackground;
  glClearColor(bg[0] / 255.0f, bg[1] / 255.0f, bg[2] / 255.0f, 1.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glBindFramebuffer(GL_FRAMEBUFFER, d.fbo.get());
  glClear(GL_COLOR_BUFFER_BIT);  // the background everywhere (Mode::None)
  checkGl("BodyRenderer setup");
}

BodyRenderer::BodyRenderer(const synth::Skeleton& skeleton, const RenderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validateOptions(options);
  Impl& d = *impl_;
  d.skeleton = skeleton;
  d.options = options;
  d.mannequin = buildMannequin(skeleton);
  const int joints = static_cast<int>(skeleton.joints.size());
  d.slot_count = joints + Impl::kExtraSlots;
  if (d.slot_count > 255) throw RenderError("skeleton", "too many joints for the renderer");
  Impl::createContext(d);
  Impl::buildProgram(d);
  Impl::setCameraAndPalette(d);
  Impl::buildGeometry(d);
  Impl::createTargets(d);
  Impl::setFixedState(d);
  d.pose = synth::restPose(d.skeleton);
  d.skin.assign(static_cast<std::size_t>(d.slot_count), glm::dmat4(1.0));
  d.models.assign(static_cast<std::size_t>(d.slot_count), glm::mat4(1.0f));
}

BodyRenderer::~BodyRenderer() = default;

namespace {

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

glm::dvec2 BodyRenderer::project(const glm::dvec3& world) const {
  const glm::dvec4 clip = impl_->view_proj * glm::dvec4(world, 1.0);
  const double x = clip.x / clip.w, y = clip.y / clip.w;
  return {(x + 1.0) * 0.5 * impl_->options.width, (1.0 - y) * 0.5 * impl_->options.height};
}

void BodyRenderer::releaseContext() { impl_->context->release(); }

const RenderOptions& BodyRenderer::options() const { return impl_->options; }
const Mannequin& BodyRenderer::mannequin() const { return impl_->mannequin; }
std::string BodyRenderer::glDescription() const { return impl_->context->description(); }
glm::dmat4 BodyRenderer::viewProjection() const { return impl_->view_proj; }

}  // namespace gesturelab::render

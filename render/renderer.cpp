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
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "render/renderer_impl.h"

namespace gesturelab::render {

namespace detail {

// Throws RenderError (subject "OpenGL") naming `where` when GL has recorded an error.
void checkGl(const char* where) {
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "%04x", static_cast<unsigned>(err));
    throw RenderError("OpenGL", std::string("error 0x") + code + " in " + where);
  }
}

}  // namespace detail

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

// The GL backends behind GlContext (OSMesa, EGL surfaceless): selection by name, context life
// cycle, errors naming the backend, and that both draw the same pixels, also when contexts of
// both live and draw interleaved in one process (they share the gl* entry points: see
// render/gl_context.cpp).
#include "render/gl_context.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/image.h"
#include "render/renderer.h"
#include "synth/animation.h"
#include "tests/synth/test_support.h"

namespace gesturelab::render {
namespace {

const synth::Animation& fig2() {
  static const synth::Animation a =
      synth::testing::synthesizeBuiltin("fig2", synth::Expressivity{});
  return a;
}

RenderOptions optionsFor(GlBackend backend, bool flat) {
  RenderOptions o;
  o.flat_colour = flat;
  o.gl_backend = backend;
  return o;
}

// Frames spread over fig2: rest, preparation, strokes, holds, retraction.
std::vector<std::size_t> sampleFrames() {
  const std::size_t n = fig2().frames.size();
  std::vector<std::size_t> k;
  for (int i = 0; i < 8; ++i) k.push_back(n * static_cast<std::size_t>(i) / 8);
  k.push_back(n - 1);
  return k;
}

double mouthAt(std::size_t k) { return 0.5 + 0.5 * std::sin(0.7 * static_cast<double>(k)); }

Image renderFrame(BodyRenderer& r, std::size_t k) {
  Image img;
  r.render(fig2().frames.at(k), mouthAt(k), img);
  return img;
}

// Pixels of exactly colour c.
int countColour(const Image& img, const Rgb& c) {
  int n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    n += img.rgba[i] == c[0] && img.rgba[i + 1] == c[1] && img.rgba[i + 2] == c[2];
  }
  return n;
}

// The largest difference of one channel between a and b (same size), and how many pixels differ.
struct Difference {
  int max_channel = 0;
  int pixels = 0;
};
Difference compare(const Image& a, const Image& b) {
  Difference d;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    int m = 0;
    for (std::size_t c = 0; c < 4; ++c) m = std::max(m, std::abs(a.rgba[i + c] - b.rgba[i + c]));
    d.max_channel = std::max(d.max_channel, m);
    d.pixels += m > 0;
  }
  return d;
}

TEST(GlBackendTest, NamesRoundTripAndAnUnknownNameIsAnError) {
  for (const GlBackend b : {GlBackend::Auto, GlBackend::OsMesa, GlBackend::Egl})
    EXPECT_EQ(parseGlBackend(toString(b)), b);
  EXPECT_EQ(toString(GlBackend::Egl), "egl");
  for (const char* bad : {"bogus", "", "EGL", "osmesa "}) {
    try {
      parseGlBackend(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const RenderError& e) {
      EXPECT_EQ(e.subject(), "GL backend");
      EXPECT_NE(e.message().find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
      EXPECT_NE(e.message().find("auto, osmesa, egl"), std::string::npos) << e.what();
    }
  }
}

// Each backend's context can be made, made current (GL answers), released (GL no longer
// answers on this thread) and destroyed, many times over.
TEST(GlBackendTest, ContextsAreCreatedCurrentReleasedAndDestroyedRepeatedly) {
  for (const auto& [backend, prefix] : {std::pair{GlBackend::OsMesa, "OSMesa: "},
                                        std::pair{GlBackend::Egl, "EGL (surfaceless): "}}) {
    SCOPED_TRACE(toString(backend));
    for (int i = 0; i < 10; ++i) {
      std::unique_ptr<GlContext> c = createGlContext(backend, 2, 2);
      ASSERT_TRUE(c);
      EXPECT_EQ(c->description().rfind(prefix, 0), 0u) << c->description();
      EXPECT_NE(c->description().find("Core Profile"), std::string::npos) << c->description();
      ASSERT_NE(glGetString(GL_VERSION), nullptr);  // current after creation
      c->release();
      EXPECT_EQ(glGetString(GL_VERSION), nullptr);
      c->release();  // not current: a no-op
      c->makeCurrent();
      ASSERT_NE(glGetString(GL_VERSION), nullptr);
      c->makeCurrent();  // already current: a no-op
      EXPECT_NE(glGetString(GL_VERSION), nullptr);
    }
    EXPECT_EQ(glGetString(GL_VERSION), nullptr);  // destroying the current one unbinds it
  }
}

// The red component of the current context's clear colour: per-context state that tells which
// context the gl* calls reach.
float clearRed() {
  GLfloat c[4] = {-1.0f, -1.0f, -1.0f, -1.0f};
  glGetFloatv(GL_COLOR_CLEAR_VALUE, c);
  return c[0];
}

// With contexts of both backends (and two of EGL, which share a display) in one process, the gl*
// calls reach the context made current last, whichever was current, drew or was destroyed
// before.
TEST(GlBackendTest, GlCallsReachTheContextMadeCurrentLast) {
  auto osmesa = createGlContext(GlBackend::OsMesa, 2, 2);
  glClearColor(0.25f, 0.0f, 0.0f, 0.0f);
  auto egl = createGlContext(GlBackend::Egl, 2, 2);
  EXPECT_EQ(clearRed(), 0.0f) << "a new EGL context has the default clear colour";
  glClearColor(0.5f, 0.0f, 0.0f, 0.0f);
  for (int i = 0; i < 3; ++i) {
    osmesa->makeCurrent();
    EXPECT_EQ(clearRed(), 0.25f) << "OSMesa, round " << i;
    egl->makeCurrent();
    EXPECT_EQ(clearRed(), 0.5f) << "EGL, round " << i;
  }
  auto egl2 = createGlContext(GlBackend::Egl, 2, 2);
  glClearColor(0.125f, 0.0f, 0.0f, 0.0f);
  osmesa->makeCurrent();
  EXPECT_EQ(clearRed(), 0.25f);
  egl->makeCurrent();
  EXPECT_EQ(clearRed(), 0.5f);
  egl2->makeCurrent();
  EXPECT_EQ(clearRed(), 0.125f);
  egl2.reset();  // the current one, sharing egl's display
  egl->makeCurrent();
  EXPECT_EQ(clearRed(), 0.5f) << "EGL after another EGL context's end";
  osmesa->makeCurrent();
  egl.reset();  // EGL still counts it current, but OSMesa holds the thread
  osmesa->makeCurrent();
  EXPECT_EQ(clearRed(), 0.25f) << "OSMesa after EGL's end";
  egl = createGlContext(GlBackend::Egl, 2, 2);
  glClearColor(0.75f, 0.0f, 0.0f, 0.0f);
  osmesa->makeCurrent();
  EXPECT_EQ(clearRed(), 0.25f);
  egl->makeCurrent();
  osmesa.reset();  // not current
  egl->makeCurrent();
  EXPECT_EQ(clearRed(), 0.75f) << "EGL after OSMesa's end";
  egl->release();
  EXPECT_EQ(glGetString(GL_VERSION), nullptr);
}

TEST(GlBackendTest, AnInvalidSizeIsARenderErrorNamingTheBackend) {
  for (const auto& [backend, subject] :
       {std::pair{GlBackend::OsMesa, "OSMesa"}, std::pair{GlBackend::Egl, "EGL"}}) {
    for (const auto& [w, h] : {std::pair{0, 2}, std::pair{2, 0}, std::pair{-4, 4}}) {
      try {
        createGlContext(backend, w, h);
        ADD_FAILURE() << toString(backend) << " accepted " << w << "x" << h;
      } catch (const RenderError& e) {
        EXPECT_EQ(e.subject(), subject) << e.what();
        EXPECT_NE(e.message().find(std::to_string(w) + "x" + std::to_string(h)), std::string::npos)
            << e.what();
      }
    }
  }
  // Auto tries both and reports both.
  try {
    createGlContext(GlBackend::Auto, 0, 2);
    ADD_FAILURE() << "auto accepted 0x2";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), "GL backend auto");
    EXPECT_NE(e.message().find("OSMesa: context size 0x2"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("EGL: context size 0x2"), std::string::npos) << e.what();
  }
}

TEST(GlBackendTest, AutoPicksOsMesaAndTheReportSaysSo) {
  EXPECT_EQ(createGlContext(GlBackend::Auto, 2, 2)->description().rfind("OSMesa: ", 0), 0u);
  const std::string report = glBackendReport();
  EXPECT_EQ(report.rfind("GL backend auto: osmesa\n", 0), 0u) << report;
  EXPECT_NE(report.find("\n  osmesa: OSMesa: "), std::string::npos) << report;
  EXPECT_NE(report.find("\n  egl: EGL (surfaceless): "), std::string::npos) << report;
  EXPECT_EQ(glGetString(GL_VERSION), nullptr) << "the report left a context current";
}

// Every sample frame of fig2 drawn by a renderer of `backend` alone (no other context exists
// meanwhile, so its pixels are that backend's, whatever the gl* calls dispatch to).
std::vector<Image> renderAlone(GlBackend backend, bool flat) {
  BodyRenderer r(fig2().skeleton, optionsFor(backend, flat));
  const std::string prefix = backend == GlBackend::Egl ? "EGL (surfaceless): " : "OSMesa: ";
  EXPECT_EQ(r.glDescription().rfind(prefix, 0), 0u) << r.glDescription();
  std::vector<Image> frames;
  for (const std::size_t k : sampleFrames()) frames.push_back(renderFrame(r, k));
  return frames;
}

// Flat mode: the same bytes from both backends (both are llvmpipe here), and the frames show the
// body (the shirt and both wrist markers found).
TEST(GlBackendTest, BothBackendsDrawTheSameFlatPixels) {
  const std::vector<Image> osmesa = renderAlone(GlBackend::OsMesa, true);
  const std::vector<Image> egl = renderAlone(GlBackend::Egl, true);
  ASSERT_EQ(osmesa.size(), egl.size());
  for (std::size_t i = 0; i < osmesa.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "frame " << sampleFrames()[i]);
    const Image &a = osmesa[i], &b = egl[i];
    EXPECT_GT(countColour(a, flatColour(Material::MarkerRight)), 20);
    EXPECT_GT(countColour(a, flatColour(Material::MarkerLeft)), 20);
    EXPECT_GT(countColour(a, flatColour(Material::Shirt)), 5000);
    EXPECT_TRUE(a.rgba == b.rgba) << compare(a, b).pixels << " pixels differ";
  }
}

// Lit (shaded, 4x multisampled) mode: the same bytes too on llvmpipe. (On a GPU the shading
// would differ by rounding; the MP4s of the default path are made with OSMesa, see Auto.)
TEST(GlBackendTest, BothBackendsDrawTheSameShadedPixels) {
  if (createGlContext(GlBackend::Egl, 2, 2)->description().find("llvmpipe") == std::string::npos) {
    GTEST_SKIP() << "EGL runs on a GPU here, not llvmpipe";
  }
  const std::vector<Image> osmesa = renderAlone(GlBackend::OsMesa, false);
  const std::vector<Image> egl = renderAlone(GlBackend::Egl, false);
  ASSERT_EQ(osmesa.size(), egl.size());
  for (std::size_t i = 0; i < osmesa.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "frame " << sampleFrames()[i]);
    const Image &a = osmesa[i], &b = egl[i];
    const Difference d = compare(a, b);
    EXPECT_EQ(d.pixels, 0) << "largest channel difference " << d.max_channel;
    EXPECT_LT(countColour(a, kLitBackground), a.width * a.height * 9 / 10);  // a body is drawn
  }
}

// Either backend's renderer survives the other's being made, drawing and being destroyed, in
// either order, and the report's contexts coming and going in between: each draws what it draws
// alone. The two differ in size (so in every GL object's size), so that a renderer whose calls
// reached the other's context would not draw its reference by chance.
TEST(GlBackendTest, ContextsOfBothBackendsCoexistInOneProcess) {
  const std::size_t k = sampleFrames()[3];
  RenderOptions small = optionsFor(GlBackend::Egl, true);
  small.width = 320;
  small.height = 240;
  Image osmesa_alone, egl_alone;
  {
    BodyRenderer r(fig2().skeleton, optionsFor(GlBackend::OsMesa, true));
    osmesa_alone = renderFrame(r, k);
  }
  {
    BodyRenderer r(fig2().skeleton, small);
    egl_alone = renderFrame(r, k);
  }
  const auto expectAlone = [&](BodyRenderer& r, const Image& alone, const char* when) {
    try {
      EXPECT_TRUE(renderFrame(r, k).rgba == alone.rgba) << when;
    } catch (const RenderError& e) {
      ADD_FAILURE() << when << ": " << e.what();
    }
  };
  auto osmesa =
      std::make_unique<BodyRenderer>(fig2().skeleton, optionsFor(GlBackend::OsMesa, true));
  expectAlone(*osmesa, osmesa_alone, "OSMesa alone");
  auto egl = std::make_unique<BodyRenderer>(fig2().skeleton, small);
  expectAlone(*osmesa, osmesa_alone, "OSMesa after EGL was made");
  expectAlone(*egl, egl_alone, "EGL after OSMesa drew");
  expectAlone(*osmesa, osmesa_alone, "OSMesa after EGL drew");
  egl.reset();
  expectAlone(*osmesa, osmesa_alone, "OSMesa after EGL's end");
  egl = std::make_unique<BodyRenderer>(fig2().skeleton, small);
  glBackendReport();
  expectAlone(*osmesa, osmesa_alone, "OSMesa after the report");
  expectAlone(*egl, egl_alone, "EGL after the report");
  expectAlone(*osmesa, osmesa_alone, "OSMesa drew last");
  osmesa.reset();
  expectAlone(*egl, egl_alone, "EGL after OSMesa's end");
}

// An EGL renderer handed to another thread (releaseContext() first) draws the same there.
TEST(GlBackendTest, AnEglRendererMovesToAnotherThread) {
  const std::size_t k = sampleFrames()[2];
  BodyRenderer egl(fig2().skeleton, optionsFor(GlBackend::Egl, true));
  const Image here = renderFrame(egl, k);
  egl.releaseContext();
  Image there;
  std::thread([&] {
    egl.render(fig2().frames.at(k), mouthAt(k), there);
    egl.releaseContext();
  }).join();
  EXPECT_TRUE(here.rgba == there.rgba);
  EXPECT_TRUE(renderFrame(egl, k).rgba == here.rgba) << "back on the first thread";
}

}  // namespace
}  // namespace gesturelab::render

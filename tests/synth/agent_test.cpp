// Agent profiles (agent.h; the shipped stimuli/data/agents/default.xml).
#include "synth/agent.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "tests/synth/error_expect.h"
#include "tests/test_data.h"

namespace gesturelab::synth {
namespace {

using synth::testing::expectSynthError;
using ::testing::HasSubstr;

void expectSameProfile(const AgentProfile& a, const AgentProfile& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.body.shoulder_height, b.body.shoulder_height);
  EXPECT_EQ(a.body.shoulder_half_width, b.body.shoulder_half_width);
  EXPECT_EQ(a.body.solar_plexus_height, b.body.solar_plexus_height);
  EXPECT_EQ(a.body.solar_plexus_front, b.body.solar_plexus_front);
  EXPECT_EQ(a.body.upper_arm, b.body.upper_arm);
  EXPECT_EQ(a.body.forearm, b.body.forearm);
  EXPECT_EQ(a.body.hand, b.body.hand);
  EXPECT_EQ(a.body.hip_height, b.body.hip_height);
  EXPECT_EQ(a.body.neck_height, b.body.neck_height);
  EXPECT_EQ(a.body.head_height, b.body.head_height);
  for (auto name : Expressivity::kNames) EXPECT_EQ(a.defaults[name], b.defaults[name]) << name;
  EXPECT_EQ(a.spc_horiz, b.spc_horiz);
  EXPECT_EQ(a.spc_vert, b.spc_vert);
  EXPECT_EQ(a.spc_front, b.spc_front);
  EXPECT_EQ(a.default_swivel, b.default_swivel);
  EXPECT_EQ(a.fitts_a, b.fitts_a);
  EXPECT_EQ(a.fitts_b0, b.fitts_b0);
  EXPECT_EQ(a.tmp_gain, b.tmp_gain);
  EXPECT_EQ(a.stroke_speedup, b.stroke_speedup);
  EXPECT_EQ(a.retract_threshold_base, b.retract_threshold_base);
  EXPECT_EQ(a.retract_threshold_gain, b.retract_threshold_gain);
  EXPECT_EQ(a.repetition_h0, b.repetition_h0);
  EXPECT_EQ(a.post_stroke_hold, b.post_stroke_hold);
  EXPECT_EQ(a.noise_amplitude, b.noise_amplitude);
  EXPECT_EQ(a.noise_frequency, b.noise_frequency);
}

SynthError parseError(const std::string& text) {
  return expectSynthError([&] { parseAgentProfile(text, "a.xml"); }, text);
}

TEST(Agent, ShippedDefaultIsTheHeaderDefaults) {
  expectSameProfile(loadAgentProfile(test_data::dataDir().agentFile()), AgentProfile{});
}

TEST(Agent, EmptyProfileIsTheDefaults) {
  expectSameProfile(parseAgentProfile("<agent/>"), AgentProfile{});
  expectSameProfile(
      parseAgentProfile("<?xml version=\"1.0\"?>\n<!-- c -->\n<agent name=\"default\">\n</agent>"),
      AgentProfile{});
}

TEST(Agent, PartialProfileKeepsDefaults) {
  const AgentProfile p = parseAgentProfile(R"(<agent name="tall">
  <body shoulder_height="1.45"/>
  <expressivity spc="0.3" oac="0.8"/>
  <timing fitts_b0="0.12"/>
  <fluidity retract_threshold_gain="0.5"/>
</agent>)");
  AgentProfile expected;
  expected.name = "tall";
  expected.body.shoulder_height = 1.45;
  expected.defaults.spc = 0.3;
  expected.defaults.oac = 0.8;
  expected.fitts_b0 = 0.12;
  expected.retract_threshold_gain = 0.5;
  expectSameProfile(p, expected);
}

TEST(Agent, EveryFieldIsRead) {
  const AgentProfile p = parseAgentProfile(R"(<agent name="x">
  <body shoulder_height="1.3" shoulder_half_width="0.2" solar_plexus_height="1.1"
        solar_plexus_front="-0.05" upper_arm="0.3" forearm="0.25" hand="0.17" hip_height="0.9"
        neck_height="1.4" head_height="1.55"/>
  <expressivity oac="0.1" spc="-0.2" tmp="0.3" flt="-0.4" pwr="0.5" rep="-0.6"/>
  <spatial horiz="0.1" vert="0.2" front="0.3" default_swivel="0.4"/>
  <timing fitts_a="0.01" fitts_b0="0.2" tmp_gain="0.3" stroke_speedup="1"/>
  <fluidity retract_threshold_base="1.2" retract_threshold_gain="0.4"/>
  <repetition h0="1.1"/>
  <hold post_stroke_hold="0.2"/>
  <noise amplitude="0" frequency="2"/>
</agent>)");
  EXPECT_EQ(p.body.shoulder_height, 1.3);
  EXPECT_EQ(p.body.shoulder_half_width, 0.2);
  EXPECT_EQ(p.body.solar_plexus_height, 1.1);
  EXPECT_EQ(p.body.solar_plexus_front, -0.05);
  EXPECT_EQ(p.body.upper_arm, 0.3);
  EXPECT_EQ(p.body.forearm, 0.25);
  EXPECT_EQ(p.body.hand, 0.17);
  EXPECT_EQ(p.body.hip_height, 0.9);
  EXPECT_EQ(p.body.neck_height, 1.4);
  EXPECT_EQ(p.body.head_height, 1.55);
  EXPECT_EQ(p.defaults.oac, 0.1);
  EXPECT_EQ(p.defaults.spc, -0.2);
  EXPECT_EQ(p.defaults.tmp, 0.3);
  EXPECT_EQ(p.defaults.flt, -0.4);
  EXPECT_EQ(p.defaults.pwr, 0.5);
  EXPECT_EQ(p.defaults.rep, -0.6);
  EXPECT_EQ(p.spc_horiz, 0.1);
  EXPECT_EQ(p.spc_vert, 0.2);
  EXPECT_EQ(p.spc_front, 0.3);
  EXPECT_EQ(p.default_swivel, 0.4);
  EXPECT_EQ(p.fitts_a, 0.01);
  EXPECT_EQ(p.fitts_b0, 0.2);
  EXPECT_EQ(p.tmp_gain, 0.3);
  EXPECT_EQ(p.stroke_speedup, 1.0);
  EXPECT_EQ(p.retract_threshold_base, 1.2);
  EXPECT_EQ(p.retract_threshold_gain, 0.4);
  EXPECT_EQ(p.repetition_h0, 1.1);
  EXPECT_EQ(p.post_stroke_hold, 0.2);
  EXPECT_EQ(p.noise_amplitude, 0.0);
  EXPECT_EQ(p.noise_frequency, 2.0);
}

TEST(Agent, Errors) {
  {  // malformed XML
    const SynthError e = parseError("<agent>\n  <body shoulder_height=\"1.4\">\n</agent>");
    EXPECT_THAT(e.what(), HasSubstr("a.xml:3:"));
    EXPECT_THAT(e.message(), HasSubstr("malformed XML"));
  }
  {  // wrong root
    const SynthError e = parseError("<profile/>");
    EXPECT_THAT(e.message(), HasSubstr("<agent>"));
    EXPECT_EQ(e.location().line, 1);
  }
  {  // unknown element, named with the expected ones
    const SynthError e = parseError("<agent>\n  <body/>\n  <legs length=\"1\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("unknown element <legs>"));
    EXPECT_THAT(e.message(), HasSubstr("<body>, <expressivity>, <spatial>, <timing>, <fluidity>"));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 3);
  }
  {  // unknown attribute, named with the expected ones
    const SynthError e =
        parseError("<agent>\n  <timing fitts_a=\"0.05\" fitts_c=\"1\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("unknown attribute 'fitts_c' on <timing>"));
    EXPECT_THAT(e.message(), HasSubstr("fitts_a, fitts_b0, tmp_gain, stroke_speedup"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 26);
  }
  {  // unknown attribute on the root
    const SynthError e = parseError("<agent id=\"3\"/>");
    EXPECT_THAT(e.message(), HasSubstr("unknown attribute 'id' on <agent>"));
    EXPECT_EQ(e.location().column, 8);
  }
  {  // non-numeric
    const SynthError e = parseError("<agent>\n\n  <body upper_arm=\"long\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("upper_arm must be a number, got \"long\""));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 9);
  }
  {  // non-numeric expressivity
    const SynthError e = parseError("<agent>\n  <expressivity oac=\"nan\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("oac must be a number"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // spc = 2, through Expressivity::validate
    const SynthError e =
        parseError("<agent>\n  <expressivity oac=\"0.5\"\n                spc=\"2\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("spc = 2 is out of range [-1, 1]"));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 17);
  }
  {  // oac -0.1
    const SynthError e = parseError("<agent><expressivity oac=\"-0.1\"/></agent>");
    EXPECT_THAT(e.message(), HasSubstr("oac = -0.1 is out of range [0, 1]"));
  }
  {  // lengths > 0
    const SynthError e = parseError("<agent>\n  <body forearm=\"0\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("forearm = 0 is out of range: must be > 0"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // factors >= 0
    const SynthError e = parseError("<agent>\n  <spatial vert=\"-0.1\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("must be >= 0"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // fitts_b0 > 0
    const SynthError e = parseError("<agent>\n  <timing fitts_b0=\"0\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("fitts_b0 = 0 is out of range"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // stroke_speedup in (0, 1]
    EXPECT_THAT(parseError("<agent><timing stroke_speedup=\"1.2\"/></agent>").message(),
                HasSubstr("(0, 1]"));
    EXPECT_THAT(parseError("<agent><timing stroke_speedup=\"0\"/></agent>").message(),
                HasSubstr("(0, 1]"));
  }
  {  // tmp_gain keeps b > 0 over tmp in [-1, 1]
    EXPECT_THAT(parseError("<agent><timing tmp_gain=\"1\"/></agent>").message(),
                HasSubstr("[0, 1)"));
  }
  {  // h0 >= 0
    const SynthError e = parseError("<agent>\n<repetition h0=\"-1\"/></agent>");
    EXPECT_THAT(e.message(), HasSubstr("h0 = -1"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // swivel in [0, pi/2]
    EXPECT_THAT(parseError("<agent><spatial default_swivel=\"2\"/></agent>").message(),
                HasSubstr("pi/2"));
  }
  {  // threshold base + gain * flt must stay > 0 over flt in [-1, 1]
    const SynthError e =
        parseError("<agent>\n  <fluidity retract_threshold_base=\"0.5\"/>\n</agent>");  // gain 0.7
    EXPECT_THAT(e.message(), HasSubstr("must stay > 0"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 3);
    EXPECT_NO_THROW(
        parseAgentProfile("<agent><fluidity retract_threshold_base=\"0.5\" "
                          "retract_threshold_gain=\"0.4\"/></agent>"));
    EXPECT_THAT(parseError("<agent><fluidity retract_threshold_gain=\"-0.1\"/></agent>").message(),
                HasSubstr("must be >= 0"));
  }
  {  // body heights out of order
    const SynthError e = parseError("<agent>\n  <body shoulder_height=\"1.0\"/>\n</agent>");
    EXPECT_THAT(e.message(), HasSubstr("body heights must increase"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // duplicate element and attribute
    EXPECT_THAT(parseError("<agent><body/>\n<body/></agent>").message(),
                HasSubstr("duplicate <body>"));
    const SynthError e = parseError("<agent><noise amplitude=\"0\" amplitude=\"1\"/></agent>");
    EXPECT_THAT(e.message(), HasSubstr("duplicate attribute 'amplitude'"));
  }
  {  // children and text inside a group
    EXPECT_THAT(parseError("<agent><body><arm/></body></agent>").message(),
                HasSubstr("attributes only"));
    EXPECT_THAT(parseError("<agent><body>tall</body></agent>").message(),
                HasSubstr("attributes only"));
    EXPECT_THAT(parseError("<agent>tall</agent>").message(), HasSubstr("unexpected text"));
  }
}

TEST(Agent, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/agent.xml";
  const SynthError e = expectSynthError([&] { loadAgentProfile(path); }, path);
  EXPECT_THAT(e.what(), HasSubstr(path));
}

TEST(Agent, ShippedProfileIsNamedAndValid) {
  const AgentProfile p = loadAgentProfile(test_data::dataDir().agentFile());
  EXPECT_EQ(p.name, "default");
  EXPECT_NO_THROW(p.defaults.validate());
}

}  // namespace
}  // namespace gesturelab::synth

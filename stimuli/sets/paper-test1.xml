<?xml version="1.0" encoding="UTF-8"?>
<!--
  The paper's first test (§6): "forced-choice comparisons between pairs of animation videos" in
  which participants "identify a single dimension and direction of change". Every dimension in
  both directions against the neutral agent, in both presentation orders, on three utterances.

  - Utterances: Helen Gurley Brown (§5.1, the paper's own example) and two of ours (weekend,
    small_box); all three carry tag intensities spread over 0.2 .. 0.9, so that Overall
    Activation adds and removes gestures, and stressed words after the affiliates, so that
    Repetition shows. Every pair differs by at least 5 px (the default threshold of
    `gesturelab stimuli build` with strict checking) at the clip size.
  - Neutral: the agent's defaults with oac 0.5 (the paper's generic agent: every tag up to 0.5).
  - Values: each dimension's ends, oac 0.2 and 1 (oac 0 would mean no gesture at all), the
    others -1 and +1: the largest change the model allows, as the paper's test needs a change a
    participant can name.
  - Video: 320x240 clips (side-by-side pairs 640x240) at 25 fps, crf 23, x264 veryfast. The
    paper era's clips were small; at 320x240 the mannequin's hands are 15 to 20 px wide and
    1 px is about 5 mm on the body, enough to see the hand shapes, and a web study's two clips
    side by side fit a laptop screen. It also keeps the whole paper set's build within minutes.
-->
<stimulus-set name="paper-test1" version="1" seed="1">
  <utterance file="data:utterances/gurley_brown.apml"/>
  <utterance file="data:utterances/weekend.apml"/>
  <utterance file="data:utterances/small_box.apml"/>
  <agent file="data:agents/default.xml"/>
  <camera view="front"/>
  <video width="320" height="240" fps="25" crf="23" x264-preset="veryfast" samples="4"/>
  <neutral oac="0.5"/>
  <single-parameter layout="side_by_side" orders="both">
    <dimension name="oac" increase="1" decrease="0.2"/>
    <dimension name="spc" increase="1" decrease="-1"/>
    <dimension name="tmp" increase="1" decrease="-1"/>
    <dimension name="flt" increase="1" decrease="-1"/>
    <dimension name="pwr" increase="1" decrease="-1"/>
    <dimension name="rep" increase="1" decrease="-1"/>
  </single-parameter>
</stimulus-set>

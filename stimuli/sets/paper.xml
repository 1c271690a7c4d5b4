<?xml version="1.0" encoding="UTF-8"?>
<!--
  Both of the paper's tests (§6) in one set: the single-parameter pairs of paper-test1.xml and
  the ranking groups of paper-test2.xml, on the same three utterances, neutral setting and video
  settings (see those files for the choices). The neutral clip of each utterance is shared by
  both tests. `./lab demo` builds this set. A test checks that its expansion is exactly the
  union of the two others'.
-->
<stimulus-set name="paper" version="1" seed="1">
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
  <combined layout="grid">
    <intent name="abrupt" strong="1" slight="0.5">
      <inconsistent tmp="1" flt="1" pwr="-1" rep="1"/>
    </intent>
    <intent name="vigorous" strong="1" slight="0.5">
      <inconsistent oac="0.9" spc="-0.7" tmp="-0.6" flt="0.3" pwr="-0.8" rep="0.5"/>
    </intent>
    <intent name="sluggish" strong="1" slight="0.5">
      <inconsistent oac="0.3" spc="0.5" tmp="0.8" flt="-0.5" pwr="0.7" rep="-0.5"/>
    </intent>
    <orders>
      <order positions="1 2 4 3"/>
      <order positions="2 3 1 4"/>
      <order positions="3 4 2 1"/>
      <order positions="4 1 3 2"/>
    </orders>
  </combined>
</stimulus-set>

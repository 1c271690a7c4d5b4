<?xml version="1.0" encoding="UTF-8"?>
<!-- The command-line tests' stimulus set: the paper's Fig. 2 utterance (2.5 s), two dimensions
     in both directions and one intent, at 128x96 so that a build takes seconds. -->
<stimulus-set name="tiny">
  <utterance file="data:utterances/fig2.apml"/>
  <video width="128" height="96" fps="25" crf="23" x264-preset="veryfast" samples="4"/>
  <neutral oac="0.5"/>
  <single-parameter layout="side_by_side" orders="both">
    <dimension name="spc" increase="1" decrease="-1"/>
    <dimension name="rep" decrease="-1"/>
  </single-parameter>
  <combined layout="grid">
    <intent name="abrupt" strong="1" slight="0.5">
      <inconsistent tmp="1" flt="1" pwr="-1" rep="1"/>
    </intent>
  </combined>
</stimulus-set>

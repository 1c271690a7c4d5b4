<?xml version="1.0" encoding="UTF-8"?>
<!-- The cluster test's stimulus set (tests/cluster/slurm_test.sh): the paper's Fig. 2 utterance
     at 128x96, one forced-choice dimension in both orders and one intent: 5 clips, 6 composites,
     11 jobs for 4 shards that share clips (every ranking grid shows 4 of the 5 clips), a build
     of 3 s. OAC down to 0 differs by 23 px from the neutral clip, above the default threshold
     (5 px) even at this size, so the set also passes strict. -->
<stimulus-set name="cluster">
  <utterance file="data:utterances/fig2.apml"/>
  <video width="128" height="96" fps="25" crf="23" x264-preset="veryfast" samples="4"/>
  <neutral oac="0.5"/>
  <single-parameter layout="side_by_side" orders="both">
    <dimension name="oac" decrease="0"/>
  </single-parameter>
  <combined layout="grid">
    <intent name="abrupt" strong="1" slight="0.5">
      <inconsistent tmp="1" flt="1" pwr="-1" rep="1"/>
    </intent>
  </combined>
</stimulus-set>

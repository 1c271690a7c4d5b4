<?xml version="1.0" encoding="UTF-8"?>
<!--
  The paper's second test (§6): a "preference ranking task of four animations" per trial: "the
  neutral, generic animation, two clips [that] were variants of the chosen expressive intent
  (strongly and slightly expressive) and one clip [with] an inconsistent assignment of
  expressivity parameters", for the intents abrupt, vigorous and sluggish.

  - Strong and slight: the intent's preset (presets.xml) at strength 1 and 0.5 from the neutral
    setting (§5.4 "slightly abrupt" interpolates between neutral and abrupt).
  - Inconsistent (ours; the paper gives no values): the intent's defining trait is kept and its
    manner is contradicted, so that the clip is recognisably "about" the intent but its
    parameters do not agree with each other:
      abrupt    keeps the fast strokes (tmp 1) but flows, is weak and repeats
                (flt 1, pwr -1, rep 1: each of abrupt's other values mirrored);
      vigorous  keeps the many gestures (oac 0.9) and their flow and rhythm (flt 0.3, rep 0.5)
                but makes them small, slow and weak (spc -0.7, tmp -0.6, pwr -0.8: mirrored);
      sluggish  keeps the few gestures (oac 0.3) and the little repetition (rep -0.5) but makes
                them wide, fast, strong and jerky (spc 0.5, tmp 0.8, pwr 0.7, flt -0.5: mirrored).
  - Orders: the four clips' positions follow the rows of a balanced 4x4 Latin square (Williams
    1949: every condition once per position, every ordered pair of neighbours once), one ranking
    group per row; 1 neutral, 2 strong, 3 slight, 4 inconsistent.
  - Utterances, neutral and video as in paper-test1.xml (a 2x2 grid of 320x240 cells: 640x480).
-->
<stimulus-set name="paper-test2" version="1" seed="1">
  <utterance file="data:utterances/gurley_brown.apml"/>
  <utterance file="data:utterances/weekend.apml"/>
  <utterance file="data:utterances/small_box.apml"/>
  <agent file="data:agents/default.xml"/>
  <camera view="front"/>
  <video width="320" height="240" fps="25" crf="23" x264-preset="veryfast" samples="4"/>
  <neutral oac="0.5"/>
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

<?xml version="1.0" encoding="UTF-8"?>
<!--
  Expressivity presets (paper §5.4, "Aggregating Parameters"; docs/design.md, "Presets").

  Format: one <preset name=".." description=".."> per preset, with one element per dimension it
  sets (<oac>, <spc>, <tmp>, <flt>, <pwr>, <rep>) holding a number in that dimension's range
  (oac in [0,1], the others in [-1,1]). A dimension a preset does not set keeps the base value
  (the agent's default, or what the command line gave).

  Applying "NAME:STRENGTH" (strength in [0,1], default 1) moves every dimension the preset sets
  linearly from the base value to the preset value: §5.4 "slightly abrupt" is obtained "by
  interpolating the pertinent parameters between 'neutral' and 'very abrupt' settings while
  leaving other parameters unchanged"; the study uses strength 1 (strong) and 0.5 (slight).
-->
<presets>
  <!--
    abrupt: exactly §5.4. Overall Activation and Spatial Extent "were disregarded (and thus left
    to the value 0) since abruptness is less apparent in the quantity of gestures or the amount of
    space". They are NOT set here, so they keep the agent's values: in this project oac = 0
    would mean no gestures at all (docs/design.md, OAC filter), and spc = 0 is the generic agent's
    value anyway. tmp = 1 speeds up the meaning-carrying strokes; flt = -1 gives jerky,
    discontinuous velocity profiles and retracts the arms between gestures; pwr = 1 forces a fist
    for beats and rapid acceleration; rep = -1 because rhythmic repetition counteracts abruptness.
  -->
  <preset name="abrupt"
          description="Paper §5.4: fast strokes, jerky and disjoint, powerful, no repetition">
    <tmp>1</tmp>
    <flt>-1</flt>
    <pwr>1</pwr>
    <rep>-1</rep>
  </preset>

  <!--
    vigorous: our values (the paper names the intent, §6, but gives no values). Energetic,
    animated action: nearly every communicative tag gets a gesture (oac 0.9: every tag up to
    intensity 0.9 is matched); wide movements (spc 0.7); fast (tmp 0.6) and forceful (pwr 0.8,
    hands closing towards a fist) strokes; beats superimposed on holds (rep 0.5, rhythmic
    drive). It differs from abrupt in staying continuous: flt 0.3 lets one gesture flow into
    the next instead of retracting, and tmp stops short of 1, so vigour reads as sustained
    energy rather than as jerks. All values stop short of the extremes so that strength 0.5
    ("slightly vigorous") remains clearly between neutral and vigorous.
  -->
  <preset name="vigorous"
          description="Ours: many, wide, fast and powerful gestures that flow into each other and repeat">
    <oac>0.9</oac>
    <spc>0.7</spc>
    <tmp>0.6</tmp>
    <flt>0.3</flt>
    <pwr>0.8</pwr>
    <rep>0.5</rep>
  </preset>

  <!--
    sluggish: our values, the opposite of vigorous on quantity, extent, speed and power. Few
    gestures (oac 0.3: only the tags of intensity <= 0.3 are matched); small movements close to
    the body (spc -0.5); slow strokes (tmp -0.8); weak, slack movement (pwr -0.7: low tension,
    loose hands, more overshoot); little repetition (rep -0.5, no rhythmic drive). flt 0.5 keeps
    the motion smooth and raises the retraction threshold so the arms linger between gestures
    instead of making the effort of returning to rest. §6 reports that sluggish was the least
    recognised intent in the paper's ranking test; these values are a starting point for the
    study, not a finding.
  -->
  <preset name="sluggish"
          description="Ours: few, small, slow and weak gestures, smooth and lingering, little repetition">
    <oac>0.3</oac>
    <spc>-0.5</spc>
    <tmp>-0.8</tmp>
    <flt>0.5</flt>
    <pwr>-0.7</pwr>
    <rep>-0.5</rep>
  </preset>
</presets>

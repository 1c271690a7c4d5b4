<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's study (Hartmann, Mancini & Pelachaud 2005, section 6) as a study definition
     (docs/formats.md section 17) over the built `paper` stimulus set (stimuli/sets/paper.xml:
     three utterances, six dimensions in both directions, three intents):
       gesturelab stimuli build paper --out out/paper
       gesturelab study serve --study study/studies/paper.xml --stimuli out/paper --db study.sqlite
     The set's 36 forced-choice pairs are dealt into 3 lists of 12, so a participant sees each
     dimension twice; the 9 ranking groups are shown to everybody. The completion code is the
     recruitment platform's and is left out here (add <completion code="..."/>). -->
<study version="1" name="paper">
  <practice trials="2"/>
  <forced-choice trials="12">
    <attention-checks count="2" max-failures="2"/>
  </forced-choice>
  <ranking/>
  <questionnaire items="age_range gender agent_experience"/>
  <slot-hold minutes="60"/>
</study>

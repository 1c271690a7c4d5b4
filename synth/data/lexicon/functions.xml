<?xml version="1.0" encoding="UTF-8"?>
<!-- Communicative function -> gesture prototype (docs/gesture-language.md, "The lexicon").
     The first rule, in file order, whose element matches the APML tag's element, whose attr (if
     given) is an attribute of the tag and whose value (if given) equals that attribute's value
     wins. Each gesture="NAME" is NAME.gesture in this folder; rest="NAME" names the rest pose. -->
<lexicon rest="rest">
  <!-- §5.1: deictic reference to the interviewer ("you"): an index point at the listener. -->
  <rule element="emphasis" attr="deictic" value="you" gesture="deictic_you"/>
  <!-- The paper's own Fig. 3 encoding of the same deictic (an open hand on the upper torso). -->
  <rule element="emphasis" attr="deictic" value="you-fig3" gesture="deictic_you_fig3"/>
  <rule element="emphasis" attr="deictic" value="listener" gesture="point_listener"/>
  <!-- §5.1: deictic to herself with both hands ("me"). -->
  <rule element="emphasis" attr="deictic" value="me" gesture="deictic_self"/>
  <rule element="emphasis" attr="deictic" value="self" gesture="deictic_self"/>
  <rule element="emphasis" attr="deictic" value="myself" gesture="deictic_self"/>
  <!-- §5.1: metaphoric rejection ("your business"). -->
  <rule element="emphasis" attr="metaphor" value="reject" gesture="reject"/>
  <rule element="emphasis" attr="metaphor" value="offer" gesture="metaphoric_offer"/>
  <!-- §5.1: a round object circumscribed ("my business"). -->
  <rule element="emphasis" attr="iconic" value="round" gesture="circumscribe"/>
  <rule element="emphasis" attr="iconic" value="object" gesture="circumscribe"/>
  <rule element="emphasis" attr="iconic" value="big" gesture="iconic_big"/>
  <rule element="emphasis" attr="iconic" value="large" gesture="iconic_big"/>
  <!-- Performatives that present something to the listener. -->
  <rule element="performative" attr="type" value="offer" gesture="metaphoric_offer"/>
  <rule element="performative" attr="type" value="suggest" gesture="metaphoric_offer"/>
  <!-- Every other emphasis (§5.1: the beat on the second "you"). Keep this rule last. -->
  <rule element="emphasis" gesture="beat"/>
</lexicon>

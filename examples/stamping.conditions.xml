<?xml version="1.0" encoding="UTF-8"?>
<!--
  Task 3 of the paper: a process with a tool (a stamp) in addition to the
  parts being handled.

  Three blank parts wait in the input tray. Each one is brought to a stamping
  station, stamped there, and then moved on to its place in the output tray:

      load-N     pick-and-place  input tray -> station
      stamp-N    stamp           at the station
      unload-N   pick-and-place  station -> output tray

  There are two stamping stations, so two parts can be worked on at the same
  time (say the robot handles part 1 while a human handles part 2). Part 3
  reuses station 1: it may be loaded only after part 1 has been taken away,
  which the edge unload-1 -> load-3 says. Without that edge the checker would
  refuse the model, because nobody could tell whether part 3 should go onto
  an empty station or onto part 1.

  Positions are fixed in a task model, so you choose which station each part
  uses. A stamp always goes onto the top face of the part lying at the
  station, which is why it is ordered after the load and before the unload.

  Bird's-eye view of the table, seen from behind the robot. Metres in the
  robot base frame: x points away from the robot towards the worker across
  the table, y points to the robot's left.

             output tray       stations        input tray
      x
    0.55                      [S2]   [S1]
    0.50        [O3]                              [I3]
    0.40        [O2]                              [I2]
    0.30        [O1]                              [I1]

      y =      +0.40         +0.06  -0.06        -0.40
                                 ^
                            robot base (0, 0)

  Tray places are 0.10 m apart, so one camera image (0.32 m x 0.24 m) sees
  most or all of a tray; the two stations are 0.12 m apart and fit in one
  image, and a hand at one place does not hide its neighbours. Every place
  is within 0.65 m of the robot's base (its reach is 0.85 m).

  This file has no <pre>/<post> conditions: `flexteam conditions` adds them.
  For stamp-1 they will say: a part lies on top at station-1 and carries no
  stamp yet (before), and the part there carries a stamp (after). For load-3
  they will require an empty station-1, since unload-1 came before it.
-->
<task name="stamping" format="1">
  <description>Stamp three parts at the stamping stations and put them into the output tray.</description>

  <workcell>
    <!-- Metres, in the robot base frame. -->
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>

    <!-- Input tray on the robot's right: one place per blank part. -->
    <position id="in-1" x="0.30" y="-0.40"/>
    <position id="in-2" x="0.40" y="-0.40"/>
    <position id="in-3" x="0.50" y="-0.40"/>

    <!-- The two stamping stations, right in front of the robot. -->
    <position id="station-1" x="0.55" y="-0.06"/>
    <position id="station-2" x="0.55" y="0.06"/>

    <!-- Output tray on the robot's left: one place per finished part. -->
    <position id="out-1" x="0.30" y="0.40"/>
    <position id="out-2" x="0.40" y="0.40"/>
    <position id="out-3" x="0.50" y="0.40"/>
  </workcell>

  <object-types>
    <!-- A light colour, so that the dark stamp stands out well on the top face
         in the camera image. Size is the edge of the top face in metres. -->
    <object-type id="part" color="#e0a040" size="0.06"/>
  </object-types>

  <objects>
    <!-- Where each part lies when the task starts: one per input tray place. -->
    <object id="part-1" type="part" at="in-1"/>
    <object id="part-2" type="part" at="in-2"/>
    <object id="part-3" type="part" at="in-3"/>
  </objects>

  <operations>
    <!-- Part 1, through station 1. -->
    <operation id="load-1"   template="pick-and-place" object="part-1" from="in-1"      to="station-1">
      <pre>
        <object-at position="in-1" type="part"/>
        <empty position="station-1"/>
      </pre>
      <post>
        <object-at position="station-1" type="part"/>
      </post>
    </operation>
    <operation id="stamp-1"  template="stamp"          object="part-1" at="station-1">
      <pre>
        <object-at position="station-1" type="part"/>
        <not-stamped position="station-1"/>
      </pre>
      <post>
        <stamped position="station-1"/>
      </post>
    </operation>
    <operation id="unload-1" template="pick-and-place" object="part-1" from="station-1" to="out-1">
      <pre>
        <object-at position="station-1" type="part"/>
        <empty position="out-1"/>
      </pre>
      <post>
        <object-at position="out-1" type="part"/>
      </post>
    </operation>
    <!-- Part 2, through station 2. -->
    <operation id="load-2"   template="pick-and-place" object="part-2" from="in-2"      to="station-2">
      <pre>
        <object-at position="in-2" type="part"/>
        <empty position="station-2"/>
      </pre>
      <post>
        <object-at position="station-2" type="part"/>
      </post>
    </operation>
    <operation id="stamp-2"  template="stamp"          object="part-2" at="station-2">
      <pre>
        <object-at position="station-2" type="part"/>
        <not-stamped position="station-2"/>
      </pre>
      <post>
        <stamped position="station-2"/>
      </post>
    </operation>
    <operation id="unload-2" template="pick-and-place" object="part-2" from="station-2" to="out-2">
      <pre>
        <object-at position="station-2" type="part"/>
        <empty position="out-2"/>
      </pre>
      <post>
        <object-at position="out-2" type="part"/>
      </post>
    </operation>
    <!-- Part 3, through station 1 once part 1 has left it. -->
    <operation id="load-3"   template="pick-and-place" object="part-3" from="in-3"      to="station-1">
      <pre>
        <object-at position="in-3" type="part"/>
        <empty position="station-1"/>
      </pre>
      <post>
        <object-at position="station-1" type="part"/>
      </post>
    </operation>
    <operation id="stamp-3"  template="stamp"          object="part-3" at="station-1">
      <pre>
        <object-at position="station-1" type="part"/>
        <not-stamped position="station-1"/>
      </pre>
      <post>
        <stamped position="station-1"/>
      </post>
    </operation>
    <operation id="unload-3" template="pick-and-place" object="part-3" from="station-1" to="out-3">
      <pre>
        <object-at position="station-1" type="part"/>
        <empty position="out-3"/>
      </pre>
      <post>
        <object-at position="out-3" type="part"/>
      </post>
    </operation>
  </operations>

  <precedence>
    <!-- Each part: load, then stamp, then unload. Each unload starts where
         the load put the part, at its station. -->
    <edge from="load-1"   to="stamp-1"/>
    <edge from="stamp-1"  to="unload-1"/>
    <edge from="load-2"   to="stamp-2"/>
    <edge from="stamp-2"  to="unload-2"/>
    <edge from="load-3"   to="stamp-3"/>
    <edge from="stamp-3"  to="unload-3"/>
    <!-- Station 1 is free again only when part 1 has been taken away. -->
    <edge from="unload-1" to="load-3"/>
  </precedence>
</task>

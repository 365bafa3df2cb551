<?xml version="1.0" encoding="UTF-8"?>
<!--
  Task 1 of the paper: a simulated assembly.

  Two identical sub-assemblies are built, one on each of two fixtures. Each is
  a tower of three parts, bottom to top: a base plate (blue), a spacer (yellow)
  and a cap (green). The parts wait in a kitting tray, one part per tray place.

  Building a tower means stacking: a pick-and-place puts its part on top of
  whatever lies at the fixture. So the order inside one tower matters (plate,
  then spacer, then cap) and is written as precedence edges; the two towers are
  independent, so a human can build one while the robot builds the other, or
  both can work on the same tower in turns.

  Bird's-eye view of the table, seen from behind the robot. Metres in the
  robot base frame: x points away from the robot towards the worker across
  the table, y points to the robot's left.

              kitting tray        fixtures
      x
    0.55                        [F2]    [F1]
    0.50     [C2]  [C1]
    0.40     [S2]  [S1]
    0.30     [P2]  [P1]

      y =   +0.45 +0.35        +0.08   -0.08
                                   ^
                              robot base (0, 0)

    P = plate, S = spacer, C = cap; 1 and 2 = the sub-assembly it belongs to.

  The tray places are 0.10 m apart and the two fixtures 0.16 m apart, so one
  camera image (0.32 m x 0.24 m) sees both fixtures, or most of the tray, at
  once, and a hand at one place does not hide its neighbours. Every place is
  within 0.68 m of the robot's base (its reach is 0.85 m).

  This file has no <pre>/<post> conditions: `flexteam conditions` adds them.
  They will say, for example, that the spacer of tower 1 may be placed only
  when the camera sees a plate on top at fixture-1, and that the first plate
  needs an empty fixture.
-->
<task name="assembly" format="1">
  <description>Build two towers of plate, spacer and cap on the two fixtures.</description>

  <workcell>
    <!-- Metres, in the robot base frame. -->
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>

    <!-- Kitting tray on the robot's left: a row per part type, a column per
         sub-assembly. -->
    <position id="plate-in-1"  x="0.30" y="0.35"/>
    <position id="plate-in-2"  x="0.30" y="0.45"/>
    <position id="spacer-in-1" x="0.40" y="0.35"/>
    <position id="spacer-in-2" x="0.40" y="0.45"/>
    <position id="cap-in-1"    x="0.50" y="0.35"/>
    <position id="cap-in-2"    x="0.50" y="0.45"/>

    <!-- The two assembly fixtures, right in front of the robot. -->
    <position id="fixture-1" x="0.55" y="-0.08"/>
    <position id="fixture-2" x="0.55" y="0.08"/>
  </workcell>

  <object-types>
    <!-- The camera tells the parts apart by colour: it only sees the top of a
         tower, so each part type needs its own colour. Size is the edge of the
         part's top face in metres. -->
    <object-type id="plate"  color="#3264c8" size="0.07"/>
    <object-type id="spacer" color="#e6c832" size="0.05"/>
    <object-type id="cap"    color="#32a050" size="0.06"/>
  </object-types>

  <objects>
    <!-- Where each part lies when the task starts: one per tray place. -->
    <object id="plate-1"  type="plate"  at="plate-in-1"/>
    <object id="plate-2"  type="plate"  at="plate-in-2"/>
    <object id="spacer-1" type="spacer" at="spacer-in-1"/>
    <object id="spacer-2" type="spacer" at="spacer-in-2"/>
    <object id="cap-1"    type="cap"    at="cap-in-1"/>
    <object id="cap-2"    type="cap"    at="cap-in-2"/>
  </objects>

  <operations>
    <!-- Each operation is named after the part it mounts. -->
    <!-- Tower 1, on fixture-1. -->
    <operation id="plate-1"  template="pick-and-place" object="plate-1"  from="plate-in-1"  to="fixture-1">
      <pre>
        <object-at position="plate-in-1" type="plate"/>
        <empty position="fixture-1"/>
      </pre>
      <post>
        <object-at position="fixture-1" type="plate"/>
      </post>
    </operation>
    <operation id="spacer-1" template="pick-and-place" object="spacer-1" from="spacer-in-1" to="fixture-1">
      <pre>
        <object-at position="spacer-in-1" type="spacer"/>
        <object-at position="fixture-1" type="plate"/>
      </pre>
      <post>
        <object-at position="fixture-1" type="spacer"/>
      </post>
    </operation>
    <operation id="cap-1"    template="pick-and-place" object="cap-1"    from="cap-in-1"    to="fixture-1">
      <pre>
        <object-at position="cap-in-1" type="cap"/>
        <object-at position="fixture-1" type="spacer"/>
      </pre>
      <post>
        <object-at position="fixture-1" type="cap"/>
      </post>
    </operation>
    <!-- Tower 2, on fixture-2. -->
    <operation id="plate-2"  template="pick-and-place" object="plate-2"  from="plate-in-2"  to="fixture-2">
      <pre>
        <object-at position="plate-in-2" type="plate"/>
        <empty position="fixture-2"/>
      </pre>
      <post>
        <object-at position="fixture-2" type="plate"/>
      </post>
    </operation>
    <operation id="spacer-2" template="pick-and-place" object="spacer-2" from="spacer-in-2" to="fixture-2">
      <pre>
        <object-at position="spacer-in-2" type="spacer"/>
        <object-at position="fixture-2" type="plate"/>
      </pre>
      <post>
        <object-at position="fixture-2" type="spacer"/>
      </post>
    </operation>
    <operation id="cap-2"    template="pick-and-place" object="cap-2"    from="cap-in-2"    to="fixture-2">
      <pre>
        <object-at position="cap-in-2" type="cap"/>
        <object-at position="fixture-2" type="spacer"/>
      </pre>
      <post>
        <object-at position="fixture-2" type="cap"/>
      </post>
    </operation>
  </operations>

  <precedence>
    <!-- Stacking order: every part goes onto the one mounted before it. The
         edges also order the three operations that put onto the same fixture,
         which the checker requires (otherwise the fixture would be ambiguous). -->
    <edge from="plate-1"  to="spacer-1"/>
    <edge from="spacer-1" to="cap-1"/>
    <edge from="plate-2"  to="spacer-2"/>
    <edge from="spacer-2" to="cap-2"/>
  </precedence>
</task>

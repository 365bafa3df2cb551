<?xml version="1.0" encoding="UTF-8"?>
<!--
  Task 2 of the paper: palletizing four bottles and sealing each with a lid.

  Four bottles (red blocks) wait in the bottle feeder, four lids (white blocks)
  in the lid feeder. Each bottle is put onto its own place of a 2 x 2 pallet,
  then sealed with a lid, which is put on top of the bottle. A lid can only go
  onto a bottle that is already on the pallet; apart from that, the bottles and
  lids can be handled in any order, by whoever is free: the robot or a human.

  Bird's-eye view of the table, seen from behind the robot. Metres in the
  robot base frame: x points away from the robot towards the worker across
  the table, y points to the robot's left.

              lid feeder      pallet       bottle feeder
      x
    0.65                    [P4]  [P3]
    0.60        [L4]                          [B4]
    0.55                    [P2]  [P1]
    0.50        [L3]                          [B3]
    0.40        [L2]                          [B2]
    0.30        [L1]                          [B1]

      y =      +0.40       +0.05 -0.05       -0.40
                               ^
                          robot base (0, 0)

  The pallet is compact, so a single camera image (0.32 m x 0.24 m) sees all
  four of its places; neighbouring feeder places are 0.10 m apart, so one image
  sees two or three of them, and a hand at one place does not hide the next.
  Every place is within 0.73 m of the robot's base (its reach is 0.85 m).

  This file has no <pre>/<post> conditions: `flexteam conditions` adds them.
-->
<task name="palletizing" format="1">
  <description>Put four bottles onto the pallet and seal each with a lid.</description>

  <workcell>
    <!-- Metres, in the robot base frame. -->
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>

    <!-- Bottle feeder: a row of four places on the robot's right. -->
    <position id="bottle-in-1" x="0.30" y="-0.40"/>
    <position id="bottle-in-2" x="0.40" y="-0.40"/>
    <position id="bottle-in-3" x="0.50" y="-0.40"/>
    <position id="bottle-in-4" x="0.60" y="-0.40"/>

    <!-- Lid feeder: a row of four places on the robot's left. -->
    <position id="lid-in-1" x="0.30" y="0.40"/>
    <position id="lid-in-2" x="0.40" y="0.40"/>
    <position id="lid-in-3" x="0.50" y="0.40"/>
    <position id="lid-in-4" x="0.60" y="0.40"/>

    <!-- The pallet in front of the robot: 2 x 2 places, 0.10 m apart. -->
    <position id="pallet-1" x="0.55" y="-0.05"/>
    <position id="pallet-2" x="0.55" y="0.05"/>
    <position id="pallet-3" x="0.65" y="-0.05"/>
    <position id="pallet-4" x="0.65" y="0.05"/>
  </workcell>

  <object-types>
    <!-- The camera tells the objects apart by colour; size is the edge of the
         object's top face in metres. A lid is a little smaller than a bottle. -->
    <object-type id="bottle" color="#c83232" size="0.06"/>
    <object-type id="lid"    color="#f0f0f0" size="0.05"/>
  </object-types>

  <objects>
    <!-- Where each object lies when the task starts: one per feeder place. -->
    <object id="bottle-1" type="bottle" at="bottle-in-1"/>
    <object id="bottle-2" type="bottle" at="bottle-in-2"/>
    <object id="bottle-3" type="bottle" at="bottle-in-3"/>
    <object id="bottle-4" type="bottle" at="bottle-in-4"/>
    <object id="lid-1"    type="lid"    at="lid-in-1"/>
    <object id="lid-2"    type="lid"    at="lid-in-2"/>
    <object id="lid-3"    type="lid"    at="lid-in-3"/>
    <object id="lid-4"    type="lid"    at="lid-in-4"/>
  </objects>

  <operations>
    <!-- Each operation is named after the object it moves. -->
    <!-- Bottles: from the feeder onto an empty pallet place. -->
    <operation id="bottle-1" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1">
      <pre>
        <object-at position="bottle-in-1" type="bottle"/>
        <empty position="pallet-1"/>
      </pre>
      <post>
        <object-at position="pallet-1" type="bottle"/>
      </post>
    </operation>
    <operation id="bottle-2" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2">
      <pre>
        <object-at position="bottle-in-2" type="bottle"/>
        <empty position="pallet-2"/>
      </pre>
      <post>
        <object-at position="pallet-2" type="bottle"/>
      </post>
    </operation>
    <operation id="bottle-3" template="pick-and-place" object="bottle-3" from="bottle-in-3" to="pallet-3">
      <pre>
        <object-at position="bottle-in-3" type="bottle"/>
        <empty position="pallet-3"/>
      </pre>
      <post>
        <object-at position="pallet-3" type="bottle"/>
      </post>
    </operation>
    <operation id="bottle-4" template="pick-and-place" object="bottle-4" from="bottle-in-4" to="pallet-4">
      <pre>
        <object-at position="bottle-in-4" type="bottle"/>
        <empty position="pallet-4"/>
      </pre>
      <post>
        <object-at position="pallet-4" type="bottle"/>
      </post>
    </operation>
    <!-- Lids: from the feeder onto the bottle at the same pallet place (the
         lid lands on top of the bottle, so `to` is the bottle's pallet place). -->
    <operation id="lid-1" template="pick-and-place" object="lid-1" from="lid-in-1" to="pallet-1">
      <pre>
        <object-at position="lid-in-1" type="lid"/>
        <object-at position="pallet-1" type="bottle"/>
      </pre>
      <post>
        <object-at position="pallet-1" type="lid"/>
      </post>
    </operation>
    <operation id="lid-2" template="pick-and-place" object="lid-2" from="lid-in-2" to="pallet-2">
      <pre>
        <object-at position="lid-in-2" type="lid"/>
        <object-at position="pallet-2" type="bottle"/>
      </pre>
      <post>
        <object-at position="pallet-2" type="lid"/>
      </post>
    </operation>
    <operation id="lid-3" template="pick-and-place" object="lid-3" from="lid-in-3" to="pallet-3">
      <pre>
        <object-at position="lid-in-3" type="lid"/>
        <object-at position="pallet-3" type="bottle"/>
      </pre>
      <post>
        <object-at position="pallet-3" type="lid"/>
      </post>
    </operation>
    <operation id="lid-4" template="pick-and-place" object="lid-4" from="lid-in-4" to="pallet-4">
      <pre>
        <object-at position="lid-in-4" type="lid"/>
        <object-at position="pallet-4" type="bottle"/>
      </pre>
      <post>
        <object-at position="pallet-4" type="lid"/>
      </post>
    </operation>
  </operations>

  <precedence>
    <!-- A bottle is sealed only after it stands on the pallet. The bottles
         follow the (implicit) start node, the lids precede the goal node. -->
    <edge from="bottle-1" to="lid-1"/>
    <edge from="bottle-2" to="lid-2"/>
    <edge from="bottle-3" to="lid-3"/>
    <edge from="bottle-4" to="lid-4"/>
  </precedence>
</task>

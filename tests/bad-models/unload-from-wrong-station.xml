<?xml version="1.0" encoding="UTF-8"?>
<!-- Part 2 is unloaded from the station where part 1 is worked on. -->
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
    <operation id="load-1"   template="pick-and-place" object="part-1" from="in-1"      to="station-1"/>
    <operation id="stamp-1"  template="stamp"          object="part-1" at="station-1"/>
    <operation id="unload-1" template="pick-and-place" object="part-1" from="station-1" to="out-1"/>
    <!-- Part 2, through station 2. -->
    <operation id="load-2"   template="pick-and-place" object="part-2" from="in-2"      to="station-2"/>
    <operation id="stamp-2"  template="stamp"          object="part-2" at="station-2"/>
    <operation id="unload-2" template="pick-and-place" object="part-2" from="station-1" to="out-2"/>
    <!-- Part 3, through station 1 once part 1 has left it. -->
    <operation id="load-3"   template="pick-and-place" object="part-3" from="in-3"      to="station-1"/>
    <operation id="stamp-3"  template="stamp"          object="part-3" at="station-1"/>
    <operation id="unload-3" template="pick-and-place" object="part-3" from="station-1" to="out-3"/>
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

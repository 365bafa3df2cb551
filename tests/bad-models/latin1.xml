<?xml version="1.0" encoding="UTF-8"?>
<!-- Saved as Latin-1 instead of UTF-8 (the é in the description). -->
<task name="palletizing" format="1">
  <description>Put two bottles on the pallet (café line) and seal each with a lid.</description>

  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="bottle-in-1" x="0.35" y="-0.40"/>
    <position id="bottle-in-2" x="0.45" y="-0.40"/>
    <position id="lid-in-1"    x="0.35" y="0.40"/>
    <position id="lid-in-2"    x="0.45" y="0.40"/>
    <position id="pallet-1"    x="0.60" y="-0.05"/>
    <position id="pallet-2"    x="0.60" y="0.05"/>
  </workcell>

  <object-types>
    <object-type id="bottle" color="#c83232" size="0.06"/>
    <object-type id="lid"    color="#f0f0f0" size="0.05"/>
  </object-types>

  <objects>
    <object id="bottle-1" type="bottle" at="bottle-in-1"/>
    <object id="bottle-2" type="bottle" at="bottle-in-2"/>
    <object id="lid-1"    type="lid"    at="lid-in-1"/>
    <object id="lid-2"    type="lid"    at="lid-in-2"/>
  </objects>

  <operations>
    <operation id="bottle-1" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>
    <operation id="bottle-2" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2"/>
    <operation id="lid-1"    template="pick-and-place" object="lid-1"    from="lid-in-1"    to="pallet-1"/>
    <operation id="lid-2"    template="pick-and-place" object="lid-2"    from="lid-in-2"    to="pallet-2"/>
    <operation id="stamp-1"  template="stamp"          object="lid-1"    at="pallet-1"/>
  </operations>

  <precedence>
    <edge from="bottle-1" to="lid-1"/>
    <edge from="bottle-2" to="lid-2"/>
    <edge from="lid-1"    to="stamp-1"/>
  </precedence>
</task>

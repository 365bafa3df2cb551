<?xml version="1.0" encoding="UTF-8"?>
<!-- A first draft with a mistake in every section. -->
<task name="palletizing" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="bottle-in-1" x="0.35" y="-0.40"/>
    <position id="lid-in-1"    x="0.35"/>
    <position id="pallet-1"    x="0.60" y="-0.05" height="0.1"/>
  </workcell>

  <object-types>
    <object-type id="bottle" color="red"     size="0.06"/>
    <object-type id="lid"    color="#f0f0f0" size="5 cm"/>
  </object-types>

  <objects>
    <object id="bottle-1" type="botle" at="bottle-in-1"/>
    <object id="lid-1"    type="lid"   at="lid-in-1"/>
  </objects>

  <operations>
    <operation id="bottle-1" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>
    <operation id="lid-1"    template="pick-and-place" object="lid-1"    from="lid-in-1"/>
    <operation id="stamp-1"  template="stamp"          object="lid-1"    at="pallet-1"/>
  </operations>

  <precedence>
    <edge from="bottle-1" to="lid-1"/>
    <edge from="lid-1"    to="stamp1"/>
  </precedence>
  <precedence>
    <edge from="lid-1"    to="stamp-1"/>
  </precedence>
</task>

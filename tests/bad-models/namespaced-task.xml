<?xml version="1.0" encoding="UTF-8"?>
<!-- A model whose editor added a default XML namespace to the root element. -->
<task name="palletizing" format="1" xmlns="urn:example:tasks">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="A" x="0.4" y="-0.3"/><position id="B" x="0.4" y="0.3"/>
  </workcell>
  <object-types><object-type id="part" color="#3264c8" size="0.05"/></object-types>
  <objects><object id="p" type="part" at="A"/></objects>
  <operations>
    <operation id="move" template="pick-and-place" object="p" from="A" to="B"/>
  </operations>
</task>

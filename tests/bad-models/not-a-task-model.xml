<?xml version="1.0" encoding="UTF-8"?>
<!-- The GraphML export of a model, given to check instead of the model. -->
<graphml xmlns="http://graphml.graphdrawing.org/xmlns">
  <graph id="palletizing" edgedefault="directed">
    <node id="start"/>
    <node id="goal"/>
    <edge id="e0" source="start" target="goal"/>
  </graph>
</graphml>

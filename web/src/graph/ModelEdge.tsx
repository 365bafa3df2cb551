//! An edge of the precedence graph: a curve from box to box, or, for the edge that closes a cycle by pointing backwards, a line round the boxes in its way.
import { BaseEdge, getBezierPath, useStore, type EdgeProps, type InternalNode, type ReactFlowState } from '@xyflow/react';
import { memo, useCallback } from 'react';
import { OP_HEIGHT, OP_WIDTH } from './layout';
import type { GraphEdge } from './nodes';
import { backLane, backPoints, roundedPath, runsBack, type Rect } from './route';

function* boxesOf(nodes: ReadonlyMap<string, InternalNode>): Iterable<Rect> {
  for (const n of nodes.values()) {
    const p = n.internals.positionAbsolute;
    // Not measured yet (just added): its nominal size, so the detour already clears it.
    yield { x: p.x, y: p.y, width: n.measured.width ?? OP_WIDTH, height: n.measured.height ?? OP_HEIGHT };
  }
}

function ModelEdgeView(props: EdgeProps<GraphEdge>) {
  const { sourceX, sourceY, targetX, targetY, sourcePosition, targetPosition } = props;
  // Only a cycle's edge: an edge that merely points left, because of where boxes were
  // dragged, drawn as a loop round the graph looked like a cycle.
  const back = props.data?.onCycle === true && runsBack({ x: sourceX, y: sourceY }, { x: targetX, y: targetY });
  // Worked out from the boxes as they stand, so the detour follows a box being dragged; a
  // forward edge, nearly all of them, looks at none.
  const lane = useStore(
    useCallback(
      (s: ReactFlowState) =>
        back ? backLane({ x: sourceX, y: sourceY }, { x: targetX, y: targetY }, boxesOf(s.nodeLookup)) : null,
      [back, sourceX, sourceY, targetX, targetY],
    ),
  );
  const path =
    lane === null
      ? getBezierPath({ sourceX, sourceY, sourcePosition, targetX, targetY, targetPosition })[0]
      : roundedPath(backPoints({ x: sourceX, y: sourceY }, { x: targetX, y: targetY }, lane));
  return (
    <BaseEdge
      id={props.id}
      path={path}
      markerStart={props.markerStart}
      markerEnd={props.markerEnd}
      style={props.style}
      interactionWidth={props.interactionWidth}
    />
  );
}

export const ModelEdge = memo(ModelEdgeView);

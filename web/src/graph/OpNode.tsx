//! How an operation, the start node and the goal node look in the precedence graph.
import { Handle, Position, useStore, type NodeProps, type ReactFlowState } from '@xyflow/react';
import { memo } from 'react';
import type { OpNode as OpNodeT, TerminalNode as TerminalNodeT } from './nodes';

/** A task object as a block in its type's colour, the way the paper's editor draws objects. */
export function ObjectBlock(props: { id: string; color: string | null; type: string | null; small?: boolean }) {
  return (
    <span className={props.small ? 'object-block small' : 'object-block'} title={props.type ? `${props.id} (${props.type})` : props.id}>
      <span className="block" style={{ background: props.color ?? 'transparent' }} data-missing={props.color ? undefined : 'true'} />
      <span className="object-name">{props.id}</span>
    </span>
  );
}

/** Below this zoom a node's text cannot be read: it is drawn as a plain block instead. */
export const COMPACT_BELOW_ZOOM = 0.4;
const compactSelector = (s: ReactFlowState) => s.transform[2] < COMPACT_BELOW_ZOOM;

function OpNodeView({ data, selected }: NodeProps<OpNodeT>) {
  const compact = useStore(compactSelector);
  const cls = ['op-node', data.severity ?? '', data.faults.length > 0 ? 'faulty' : '', selected ? 'selected' : '', compact ? 'compact' : '']
    .filter(Boolean)
    .join(' ');
  if (compact) {
    // Zoomed far out the whole graph is in view: few elements per node keep edits and
    // panning fast on hundreds of operations.
    return (
      <div className={cls} data-testid="op-node" data-op={data.id} data-severity={data.severity ?? 'none'} title={data.id}>
        <Handle type="target" position={Position.Left} className="handle" data-testid="handle-in" />
        <span className="block" style={{ background: data.object?.color ?? 'transparent' }} />
        <span className="op-id">{data.id}</span>
        <span className="op-params" data-testid="op-params">
          {data.params.map((p) => p.value || '?').join(' → ')}
        </span>
        <Handle type="source" position={Position.Right} className="handle" data-testid="handle-out" />
      </div>
    );
  }
  return (
    <div className={cls} data-testid="op-node" data-op={data.id} data-severity={data.severity ?? 'none'}>
      <Handle type="target" position={Position.Left} className="handle" data-testid="handle-in" />
      <div className="op-head">
        {/* Cut short when long: the tooltip gives it whole. */}
        <span className="op-id" title={data.id}>
          {data.id}
        </span>
        {data.copy !== null && (
          <span className="op-copy" data-testid="op-copy" title="An operation before it in the file has the same id (E101)">
            copy {data.copy}
          </span>
        )}
        <span className="op-template">{data.template}</span>
        {data.problems.length > 0 && (
          <span className={`badge ${data.severity}`} title={data.problems.join('\n')} data-testid="op-problems">
            {data.problems.length}
          </span>
        )}
      </div>
      <div className="op-body">
        {data.object ? (
          <ObjectBlock id={data.object.id} color={data.object.color} type={data.object.type} />
        ) : (
          <span className="missing">no object</span>
        )}
        <span className="op-params" data-testid="op-params">
          {data.params.map((p, i) => (
            <span key={p.name} className={p.unknown ? 'param unknown' : 'param'} title={p.name}>
              {i > 0 && <span className="arrow">{data.template === 'pick-and-place' ? ' → ' : ', '}</span>}
              {p.value || `(${p.name}?)`}
            </span>
          ))}
        </span>
      </div>
      {data.conditions && (
        <div className="op-conditions" data-testid="op-conditions">
          <div title={data.conditions.pre.join('\n')}>
            <b>pre</b> {data.conditions.pre.join('; ') || '—'}
          </div>
          <div title={data.conditions.post.join('\n')}>
            <b>post</b> {data.conditions.post.join('; ') || '—'}
          </div>
        </div>
      )}
      {data.hints.length > 0 && <div className="op-hints">{data.hints.join(' · ')}</div>}
      {data.problems.length > 0 && (
        <div className={`op-problem ${data.severity}`} data-testid="op-problem">
          {data.problems[0]}
        </div>
      )}
      {data.faults.length > 0 && (
        <div className="op-fault" data-testid="op-fault" title={data.faults.join('\n')}>
          ⚠ {data.faults[0]}
        </div>
      )}
      <Handle type="source" position={Position.Right} className="handle" data-testid="handle-out" />
    </div>
  );
}

export const OpNodeComponent = memo(OpNodeView);

function TerminalView({ data }: NodeProps<TerminalNodeT>) {
  return (
    <div className={`terminal-node ${data.role}`} data-testid={`${data.role}-node`}>
      {data.role === 'goal' && <Handle type="target" position={Position.Left} className="handle" />}
      <span>{data.label}</span>
      {data.role === 'start' && <Handle type="source" position={Position.Right} className="handle" />}
    </div>
  );
}

export const TerminalNodeComponent = memo(TerminalView);

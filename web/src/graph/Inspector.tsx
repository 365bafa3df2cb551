//! The inspector: a form for the selected operation, edge, object, object type or position,
//! the task's name and description, and the list of every diagnostic.
import type { DiagnosticView, Edit, IdKind, ModelView, OperationView, TargetKind } from '../api/types';
import { diagnosticsOf, diagnosticsOfField, onLinesOf, problemPlace, reachWarnings, summary, targetOf } from '../model/diagnostics';
import { edgeEnds } from '../model/ids';
import { parseOpNodeId } from './nodes';
import { deletionLeaves, operationsNaming } from '../model/uses';
import { useStudio, type Selection } from '../studio';
import { CommitInput, ProblemButton, Problems, useIdOptions } from '../ui/fields';
import { templatesOf } from './Palette';

const CAPABILITIES = ['', 'robot-preferred', 'human-preferred', '0', '0.5', '1', '2', '5', '10'];

function setOp(id: string, params: [string, string][], extra: Partial<Record<'robot_duration_s' | 'human_duration_s' | 'capability', string>> = {}) {
  return {
    kind: 'set_operation' as const,
    id,
    params,
    robot_duration_s: extra.robot_duration_s ?? null,
    human_duration_s: extra.human_duration_s ?? null,
    capability: extra.capability ?? null,
  };
}

/** Deletes the selected element; the selection goes, since its element does. */
/**
 * Deletes at once, or, when `leaves` says what would be left naming the element (the
 * operations that use a position), asks first: those references break, and the problems
 * they make are listed far from the button.
 */
function DeleteButton({ testid, label, edit, what, leaves }: { testid: string; label: string; edit: Edit; what?: string; leaves?: string | null }) {
  const s = useStudio();
  const remove = () => {
    s.select(null);
    void s.edit([edit]);
  };
  return (
    <button
      className="danger"
      data-testid={testid}
      onClick={() => {
        if (!leaves) return remove();
        s.ask({
          title: `${label}?`,
          body: `${what ? `${what}: ` : ''}${leaves}. Deleted, it leaves them naming something that is not there, each then a problem to mend. Undo (Ctrl+Z) brings it back.`,
          confirm: label,
          onConfirm: remove,
        });
      }}
    >
      {label}
    </button>
  );
}

const DELETES = {
  position: { testid: 'delete-position', label: 'Delete position' },
  object: { testid: 'delete-object', label: 'Delete object' },
  object_type: { testid: 'delete-object-type', label: 'Delete type' },
} as const;

/** Deletes a position, an object or an object type, asking first while the model names it. */
function DeleteElement({ what, id, model }: { what: keyof typeof DELETES; id: string; model: ModelView }) {
  const s = useStudio();
  const edit: Edit =
    what === 'position' ? { kind: 'remove_position', id } : what === 'object' ? { kind: 'remove_object', id } : { kind: 'remove_object_type', id };
  return (
    <DeleteButton {...DELETES[what]} edit={edit} what={id} leaves={deletionLeaves(model, templatesOf(s.workspace?.templates), what, id)} />
  );
}

/**
 * The element's id. Changing it renames the element and every reference the model makes
 * to it (edges, parameters, conditions), so a domain expert can fix a name at any time.
 */
function IdField({ what, id }: { what: IdKind & TargetKind; id: string }) {
  const s = useStudio();
  return (
    <label className="field">
      <span className="label" title="Renaming also renames every reference to it in the model">
        id
      </span>
      <CommitInput
        data-testid="element-id"
        value={id}
        spellCheck={false}
        onCommit={async (typed) => {
          const to = typed.trim();
          if (to === '') {
            s.notify({ kind: 'error', text: `An id cannot be blank: type a new one, or press Escape to keep ${id}.`, refused: true });
            return false;
          }
          // The selection follows the rename by itself (see `followSelection`): selecting
          // here would take it back from another element clicked meanwhile.
          return to === id || (await s.edit([{ kind: 'rename', what, id, to }]));
        }}
      />
    </label>
  );
}

function OperationForm({ op, model }: { op: OperationView; model: ModelView }) {
  const s = useStudio();
  const template = templatesOf(s.workspace?.templates).find((t) => t.name === op.template);
  const value = (name: string) => op.params.find(([n]) => n === name)?.[1] ?? '';
  // Problems of a later operation with the same id (E101) are that one's, not this form's.
  const copies = model.operations.filter((o) => o.id === op.id).slice(1);
  const mine = (d: DiagnosticView) => !copies.some((o) => onLinesOf(d, o));
  const field = (f: string) => diagnosticsOfField(s.diagnostics, 'operation', op.id, f).filter(mine);
  const own = diagnosticsOf(s.diagnostics, 'operation', op.id).filter(mine);
  const general = [...own.filter((d) => !targetOf(d)?.field), ...reachWarnings(s.diagnostics, op)];
  const conditions = s.doc?.conditions[op.id];
  const faults = s.faultsByOp.get(op.id) ?? [];
  const preds = model.edges.filter((e) => e.to === op.id);
  const succs = model.edges.filter((e) => e.from === op.id);
  const others = model.operations.filter((o) => o.id !== op.id && !preds.some((e) => e.from === o.id));

  const objectIds = model.objects.map((o) => o.id);
  const positionIds = model.positions.map((q) => q.id);
  const objectIndex = new Set(objectIds);
  const positionIndex = new Set(positionIds);
  const objectOptions = useIdOptions(objectIds);
  const positionOptions = useIdOptions(positionIds);

  const change = (name: string, v: string) => {
    const params: [string, string][] = [[name, v]];
    // Choosing the object of a move whose start is still open fills in where the object lies.
    if (name === 'object' && template?.params.some((p) => p.name === 'from') && !value('from')) {
      const at = model.objects.find((o) => o.id === v)?.at;
      if (at) params.push(['from', at]);
    }
    void s.edit([setOp(op.id, params)]);
  };

  return (
    <div className="form" data-testid="op-form" data-op={op.id}>
      <h3>
        Operation <code>{op.id}</code> <span className="muted">{op.template}</span>
      </h3>
      <IdField what="operation" id={op.id} />
      {template?.description && <p className="muted">{template.description}</p>}
      {!template && <p className="problems error">Unknown template {op.template}.</p>}
      {(template?.params ?? []).map((p) => {
        const v = value(p.name);
        const known = p.kind === 'object' ? objectIndex : positionIndex;
        const unknown = v !== '' && !known.has(v);
        return (
          <label key={p.name} className={field(p.name).length > 0 ? 'field has-problem' : 'field'}>
            <span className="label" title={p.help}>
              {p.name}
            </span>
            <select data-testid={`param-${p.name}`} value={v} onChange={(e) => change(p.name, e.target.value)}>
              <option value="">— choose {p.kind === 'object' ? 'an object' : 'a position'} —</option>
              {unknown && <option value={v}>{v} (not in the model)</option>}
              {p.kind === 'object' ? objectOptions : positionOptions}
            </select>
            <Problems list={field(p.name)} />
          </label>
        );
      })}
      <details className="hints">
        <summary>Timing and capability hints</summary>
        {(['robot', 'human'] as const).map((who) => {
          const key = `${who}_duration_s` as const;
          const v = op[key];
          return (
            <label className="field" key={who}>
              <span className="label">{who} duration (s)</span>
              <CommitInput
                data-testid={`${who}-duration`}
                inputMode="decimal"
                placeholder={who === 'robot' ? "from the arm's travel" : 'nominal'}
                value={v === null ? '' : String(v)}
                onCommit={(text) => s.edit([setOp(op.id, [], { [key]: text.trim() })])}
              />
              <Problems list={field(`${who}-duration-s`)} />
            </label>
          );
        })}
        <label className="field">
          <span className="label">capability</span>
          <select
            data-testid="capability"
            value={op.capability ?? ''}
            onChange={(e) => void s.edit([setOp(op.id, [], { capability: e.target.value })])}
          >
            {[...new Set([...CAPABILITIES, op.capability ?? ''])].map((c) => (
              <option key={c} value={c}>
                {c === '' ? 'neutral (1)' : c}
              </option>
            ))}
          </select>
          <Problems list={field('capability')} />
        </label>
      </details>
      <Problems list={general} testid="op-form-problem" />
      {faults.length > 0 && (
        <ul className="faults" data-testid="op-form-faults">
          {faults.map((f, i) => (
            <li key={i}>
              ⚠ <b>{f.kind.replace(/_/g, ' ')}</b> at {f.t_s.toFixed(1)} s: {f.message}
            </li>
          ))}
        </ul>
      )}
      <div className="conditions" data-testid="conditions">
        <h4>Generated conditions</h4>
        {conditions ? (
          <>
            <div>
              <b>before</b>
              <ul>
                {conditions.pre.map((c, i) => (
                  <li key={i}>{c}</li>
                ))}
              </ul>
            </div>
            <div>
              <b>after</b>
              <ul>
                {conditions.post.map((c, i) => (
                  <li key={i}>{c}</li>
                ))}
              </ul>
            </div>
          </>
        ) : (
          <p className="muted">Shown once the model has no errors that prevent them.</p>
        )}
      </div>
      <div className="links">
        <h4>Comes after</h4>
        <ul>
          {preds.map((e) => (
            <li key={e.from}>
              <button className="link" onClick={() => s.select({ kind: 'operation', id: e.from })}>
                {e.from}
              </button>
              <button
                className="small"
                data-testid="remove-pred"
                title="remove this edge"
                onClick={() => void s.edit([{ kind: 'remove_edge', from: e.from, to: op.id }])}
              >
                ✕
              </button>
            </li>
          ))}
        </ul>
        <select
          data-testid="add-pred"
          value=""
          onChange={(e) => e.target.value && void s.edit([{ kind: 'add_edge', from: e.target.value, to: op.id }])}
        >
          <option value="">+ must come after…</option>
          {others.map((o) => (
            <option key={o.id} value={o.id}>
              {o.id}
            </option>
          ))}
        </select>
        <h4>Comes before</h4>
        <ul>
          {succs.map((e) => (
            <li key={e.to}>
              <button className="link" onClick={() => s.select({ kind: 'operation', id: e.to })}>
                {e.to}
              </button>
            </li>
          ))}
        </ul>
      </div>
      <DeleteButton testid="delete-op" label="Delete operation" edit={{ kind: 'remove_operation', id: op.id }} />
    </div>
  );
}

function EdgeForm({ id }: { id: string }) {
  const s = useStudio();
  const [from, to] = edgeEnds(id);
  return (
    <div className="form" data-testid="edge-form">
      <h3>Edge</h3>
      <p>
        <button className="link" onClick={() => s.select({ kind: 'operation', id: from })}>
          {from}
        </button>{' '}
        must be finished before{' '}
        <button className="link" onClick={() => s.select({ kind: 'operation', id: to })}>
          {to}
        </button>{' '}
        may start.
      </p>
      <Problems list={diagnosticsOf(s.diagnostics, 'edge', id)} />
      <DeleteButton testid="delete-edge" label="Delete edge" edit={{ kind: 'remove_edge', from, to }} />
    </div>
  );
}

export function ObjectForm({ id, model }: { id: string; model: ModelView }) {
  const s = useStudio();
  const o = model.objects.find((x) => x.id === id);
  const positionOptions = useIdOptions(model.positions.map((p) => p.id));
  if (!o) return null;
  const field = (f: string) => diagnosticsOfField(s.diagnostics, 'object', id, f);
  const users = operationsNaming(model, templatesOf(s.workspace?.templates), 'object', id);
  return (
    <div className="form" data-testid="object-form" data-object={id}>
      <h3>
        Object <code>{id}</code>
      </h3>
      <IdField what="object" id={id} />
      <label className="field">
        <span className="label">type</span>
        <select
          data-testid="object-type"
          value={o.type}
          onChange={(e) => void s.edit([{ kind: 'set_object', id, type: e.target.value, at: null }])}
        >
          {!model.object_types.some((t) => t.id === o.type) && <option value={o.type}>{o.type} (not in the model)</option>}
          {model.object_types.map((t) => (
            <option key={t.id} value={t.id}>
              {t.id}
            </option>
          ))}
        </select>
        <Problems list={field('type')} />
      </label>
      <label className="field">
        <span className="label">lies at the start on</span>
        <select
          data-testid="object-at"
          value={o.at}
          onChange={(e) => void s.edit([{ kind: 'set_object', id, type: null, at: e.target.value }])}
        >
          {!model.positions.some((p) => p.id === o.at) && <option value={o.at}>{o.at} (not in the model)</option>}
          {positionOptions}
        </select>
        <Problems list={field('at')} />
      </label>
      <Problems list={diagnosticsOf(s.diagnostics, 'object', id).filter((d) => !targetOf(d)?.field)} />
      {users.length > 0 && (
        <p className="muted">
          Handled by{' '}
          {users.map((u, i) => (
            <span key={u}>
              {i > 0 && ', '}
              <button className="link" onClick={() => s.select({ kind: 'operation', id: u })}>
                {u}
              </button>
            </span>
          ))}
        </p>
      )}
      <DeleteElement what="object" id={id} model={model} />
    </div>
  );
}

function ObjectTypeForm({ id, model }: { id: string; model: ModelView }) {
  const s = useStudio();
  const t = model.object_types.find((x) => x.id === id);
  if (!t) return null;
  const field = (f: string) => diagnosticsOfField(s.diagnostics, 'object_type', id, f);
  return (
    <div className="form" data-testid="object-type-form">
      <h3>
        Object type <code>{id}</code>
      </h3>
      <IdField what="object_type" id={id} />
      <label className="field">
        <span className="label">colour of the top face</span>
        <input
          type="color"
          data-testid="type-color"
          value={/^#[0-9a-fA-F]{6}$/.test(t.color) ? t.color : '#000000'}
          onChange={(e) => void s.edit([{ kind: 'set_object_type', id, color: e.target.value, size: null }])}
        />
        <Problems list={field('color')} />
      </label>
      <label className="field">
        <span className="label">size (edge of the top face, m)</span>
        <CommitInput
          data-testid="type-size"
          inputMode="decimal"
          value={String(t.size)}
          onCommit={(v) => {
            const size = Number(v);
            if (size > 0) return s.edit([{ kind: 'set_object_type', id, color: null, size }]);
            s.notify({ kind: 'error', text: 'The size must be a number of metres above 0.', refused: true });
            return false;
          }}
        />
        <Problems list={field('size')} />
      </label>
      <Problems list={diagnosticsOf(s.diagnostics, 'object_type', id).filter((d) => !targetOf(d)?.field)} />
      <DeleteElement what="object_type" id={id} model={model} />
    </div>
  );
}

export function PositionForm({ id, model }: { id: string; model: ModelView }) {
  const s = useStudio();
  const p = model.positions.find((x) => x.id === id);
  if (!p) return null;
  const here = model.objects.filter((o) => o.at === id);
  const move = (x: number, y: number) => {
    if (Number.isFinite(x) && Number.isFinite(y)) return s.edit([{ kind: 'move_position', id, x, y }]);
    s.notify({ kind: 'error', text: 'Coordinates are numbers of metres, e.g. 0.35.', refused: true });
    return Promise.resolve(false);
  };
  return (
    <div className="form" data-testid="position-form" data-position={id}>
      <h3>
        Position <code>{id}</code>
      </h3>
      <IdField what="position" id={id} />
      <div className="row">
        <label className="field">
          <span className="label">x (m, away from the robot)</span>
          <CommitInput data-testid="position-x" inputMode="decimal" value={String(p.x)} onCommit={(v) => move(Number(v), p.y)} />
        </label>
        <label className="field">
          <span className="label">y (m, to its left)</span>
          <CommitInput data-testid="position-y" inputMode="decimal" value={String(p.y)} onCommit={(v) => move(p.x, Number(v))} />
        </label>
      </div>
      <Problems list={diagnosticsOf(s.diagnostics, 'position', id)} />
      <p className="muted">
        {here.length === 0 ? 'Nothing lies here at the start.' : `At the start: ${here.map((o) => o.id).join(' under ')}.`}
      </p>
      <DeleteElement what="position" id={id} model={model} />
    </div>
  );
}

/**
 * The second or later operation of an id another took first (E101). Edits reach the first
 * one only, so this one is shown, with its own problems, and the way out: rename the first,
 * and this one keeps the id and whatever names it.
 */
function CopyForm({ op, copy }: { op: OperationView; copy: number }) {
  const s = useStudio();
  const problems = (s.doc?.diagnostics ?? []).filter((d) => onLinesOf(d, op));
  return (
    <div className="form" data-testid="op-copy-form" data-op={op.id}>
      <h3>
        Operation {op.id} <span className="muted">(copy {copy}, line {op.line})</span>
      </h3>
      <p>
        An operation before this one in the file has the id <code>{op.id}</code> too. The studio edits the first one: rename it
        to tell the two apart, and this one keeps the id, its edges and everything that names it.
      </p>
      <p className="muted">
        {op.template}: {op.params.map(([n, v]) => `${n} ${v || '?'}`).join(', ')}
      </p>
      <button data-testid="select-first-copy" onClick={() => s.select({ kind: 'operation', id: op.id, field: 'id' })}>
        Rename the first {op.id}
      </button>
      <Problems list={problems} />
    </div>
  );
}

function TaskForm({ model }: { model: ModelView }) {
  const s = useStudio();
  return (
    <div className="form" data-testid="task-form">
      <h3>Task</h3>
      <label className="field">
        <span className="label">name</span>
        <CommitInput
          data-testid="task-name"
          value={model.name}
          onCommit={(v) => {
            if (v.trim()) return s.edit([{ kind: 'set_task', name: v.trim(), description: null }]);
            s.notify({ kind: 'error', text: 'A task needs a name: type one, or press Escape to keep the old one.', refused: true });
            return false;
          }}
        />
      </label>
      <label className="field">
        <span className="label">description</span>
        <CommitInput
          data-testid="task-description"
          value={model.description ?? ''}
          onCommit={(v) => s.edit([{ kind: 'set_task', name: null, description: v.trim() }])}
        />
      </label>
      <p className="muted">
        {count(model.operations.length, 'operation')}, {count(model.edges.length, 'edge')},{' '}
        {count(model.objects.length, 'object')}, {count(model.positions.length, 'position')}.
      </p>
    </div>
  );
}

function selectionOf(d: DiagnosticView): Selection | null {
  const t = targetOf(d);
  if (!t || t.kind === 'task') return null;
  return { kind: t.kind, id: t.id, field: t.field };
}

export function DiagnosticsList() {
  const s = useStudio();
  const list = s.doc?.diagnostics ?? [];
  return (
    <div className="diagnostics" data-testid="diagnostics-list">
      <h3>
        Problems <span className="muted">({summary(list)})</span>
      </h3>
      <ul>
        {list.map((d, i) => {
          const sel = selectionOf(d);
          return (
            <li key={i} className={d.severity} data-testid="diagnostic" data-code={d.code}>
              <ProblemButton diagnostic={d} onSelect={sel ? () => s.select(sel) : undefined} place={problemPlace(d)} />
            </li>
          );
        })}
      </ul>
    </div>
  );
}

export function Inspector() {
  const s = useStudio();
  const model = s.doc?.model;
  const sel = s.selection;
  let body = null;
  if (model && sel) {
    if (sel.kind === 'operation') {
      const { id, copy } = parseOpNodeId(sel.id);
      if (copy !== null) {
        const op = model.operations.filter((o) => o.id === id)[copy - 1];
        if (op) body = <CopyForm op={op} copy={copy} />;
      } else {
        const op = model.operations.find((o) => o.id === sel.id);
        if (op) body = <OperationForm op={op} model={model} />;
      }
    } else if (sel.kind === 'edge') body = <EdgeForm id={sel.id} />;
    else if (sel.kind === 'object') body = <ObjectForm id={sel.id} model={model} />;
    else if (sel.kind === 'object_type') body = <ObjectTypeForm id={sel.id} model={model} />;
    else if (sel.kind === 'position') body = <PositionForm id={sel.id} model={model} />;
  }
  return (
    <aside className="inspector" data-testid="inspector">
      {body ?? (model ? <TaskForm model={model} /> : null)}
      <DiagnosticsList />
    </aside>
  );
}

/** "1 edge", "2 edges". */
function count(n: number, noun: string): string {
  return `${n} ${noun}${n === 1 ? '' : 's'}`;
}

//! The palette: add operations of each template, object types, and objects of each type.
import { useMemo, useState, type RefObject } from 'react';
import type { ModelView, TemplateInfo } from '../api/types';
import { diagnosticsOf, worst } from '../model/diagnostics';
import { freshId, sanitize } from '../model/ids';
import { useStudio } from '../studio';
import type { GraphApi } from './EditorView';
import { ObjectBlock } from './OpNode';

/** The templates the server knows; the two built-in ones until the workspace has loaded. */
export function templatesOf(templates: readonly TemplateInfo[] | undefined): TemplateInfo[] {
  if (templates && templates.length > 0) return [...templates];
  return [
    {
      name: 'pick-and-place',
      description: 'take an object from one position and put it on another',
      params: [
        { name: 'object', kind: 'object', help: 'the object' },
        { name: 'from', kind: 'position', help: 'where it is picked' },
        { name: 'to', kind: 'position', help: 'where it is put' },
      ],
    },
    {
      name: 'stamp',
      description: 'stamp the object on top at a position',
      params: [
        { name: 'object', kind: 'object', help: 'the object' },
        { name: 'at', kind: 'position', help: 'where it lies' },
      ],
    },
  ];
}

/** Colours that differ clearly from each other, the grey table, skin and the dark stamp. */
const TYPE_COLORS = ['#c83232', '#f0f0f0', '#2f6fd0', '#e8c020', '#30a050', '#9040c0', '#f08020', '#20b0b0'];

/** A position for a new object: the first one nothing lies on at the start, else the first. */
export function freePosition(model: ModelView): string | null {
  const used = new Set(model.objects.map((o) => o.at));
  return model.positions.find((p) => !used.has(p.id))?.id ?? model.positions[0]?.id ?? null;
}

function opPrefix(template: string): string {
  return template === 'pick-and-place' ? 'place' : sanitize(template);
}

/**
 * The list of objects, as chips in their type's colour. Rebuilt only when what it shows
 * changes: a large model has hundreds of objects and most edits touch none of them.
 */
function useObjectChips(model: ModelView | null) {
  const s = useStudio();
  const selected = s.selection?.kind === 'object' ? s.selection.id : null;
  const rows = (model?.objects ?? []).map((o) => {
    const color = model?.object_types.find((t) => t.id === o.type)?.color ?? null;
    return [o.id, o.type, o.at, color, worst(diagnosticsOf(s.diagnostics, 'object', o.id))] as const;
  });
  const key = JSON.stringify([rows, selected]);
  const select = s.select;
  return useMemo(
    () => (
      <ul className="chips">
        {rows.map(([id, type, at, color, severity]) => (
          <li key={id}>
            <button
              className={`chip ${selected === id ? 'selected' : ''} ${severity ?? ''}`}
              data-testid="object-item"
              data-object={id}
              onClick={() => select({ kind: 'object', id })}
            >
              <ObjectBlock id={id} color={color} type={type} small />
              <span className="muted"> @ {at}</span>
            </button>
          </li>
        ))}
      </ul>
    ),
    // The key stands for rows and selection; select is stable.
    [key, select],
  );
}

export function Palette({ graph }: { graph: RefObject<GraphApi | null> }) {
  const s = useStudio();
  const model = s.doc?.model;
  const [typeForm, setTypeForm] = useState<{ id: string; color: string; size: string } | null>(null);
  const objectChips = useObjectChips(model ?? null);
  if (!model) {
    return (
      <aside className="palette" data-testid="palette">
        <p className="muted">This text is not a task model; fix it in a text editor first.</p>
      </aside>
    );
  }
  const templates = templatesOf(s.workspace?.templates);

  const addOperation = async (t: TemplateInfo) => {
    const id = freshId(
      model.operations.map((o) => o.id),
      opPrefix(t.name),
    );
    const spot = graph.current?.freeSpot();
    if (spot) graph.current?.reserve(id, spot);
    const ok = await s.edit([{ kind: 'add_operation', id, template: t.name, params: [] }]);
    if (ok) s.select({ kind: 'operation', id });
  };

  const addObject = async (type: string) => {
    const at = freePosition(model);
    if (!at) {
      s.notify({ kind: 'error', text: 'Objects lie at positions: add a position in the Workcell view first.' });
      return;
    }
    const id = freshId(
      model.objects.map((o) => o.id),
      type,
    );
    const ok = await s.edit([{ kind: 'add_object', id, type, at }]);
    if (ok) s.select({ kind: 'object', id });
  };

  const openTypeForm = () => {
    const used = new Set(model.object_types.map((t) => t.color.toLowerCase()));
    setTypeForm({
      id: freshId(
        model.object_types.map((t) => t.id),
        'part',
      ),
      color: TYPE_COLORS.find((c) => !used.has(c)) ?? TYPE_COLORS[0],
      size: '0.05',
    });
  };

  const addType = async () => {
    if (!typeForm) return;
    const id = sanitize(typeForm.id);
    const size = Number(typeForm.size);
    if (!id) {
      s.notify({ kind: 'error', text: 'Give the object type a name (letters, digits and hyphens).', refused: true });
      return;
    }
    if (!(size > 0)) {
      s.notify({ kind: 'error', text: `The size must be a number of metres above 0 (the edge of the top face, e.g. 0.05), not ${typeForm.size.trim() || 'nothing'}.`, refused: true });
      return;
    }
    const ok = await s.edit([{ kind: 'add_object_type', id, color: typeForm.color, size }]);
    if (ok) {
      setTypeForm(null);
      s.select({ kind: 'object_type', id });
      // Say so when the name was changed to make an id of it, rather than silently.
      if (id !== typeForm.id.trim()) {
        s.notify({ kind: 'info', text: `The object type is named \`${id}\`: ids use letters, digits and hyphens.` });
      }
    }
  };

  const isSel = (kind: string, id: string) => s.selection?.kind === kind && s.selection.id === id;

  return (
    <aside className="palette" data-testid="palette">
      <section>
        <h3>Add an operation</h3>
        {templates.map((t) => (
          <button
            key={t.name}
            className="palette-item"
            data-testid={`palette-op-${t.name}`}
            title={t.description}
            onClick={() => void addOperation(t)}
          >
            + {t.name}
          </button>
        ))}
      </section>
      <section>
        <h3>Object types</h3>
        <ul className="chips">
          {model.object_types.map((t) => (
            <li key={t.id}>
              <button
                className={`chip ${isSel('object_type', t.id) ? 'selected' : ''} ${worst(diagnosticsOf(s.diagnostics, 'object_type', t.id)) ?? ''}`}
                data-testid="object-type-item"
                data-type={t.id}
                onClick={() => s.select({ kind: 'object_type', id: t.id })}
              >
                <span className="block" style={{ background: t.color }} /> {t.id}
                <span className="muted"> {t.size} m</span>
              </button>
            </li>
          ))}
        </ul>
        {typeForm ? (
          <div className="inline-form" data-testid="new-type-form">
            <label>
              name
              <input
                data-testid="new-type-id"
                value={typeForm.id}
                onChange={(e) => setTypeForm({ ...typeForm, id: e.target.value })}
              />
            </label>
            <label>
              colour
              <input
                type="color"
                data-testid="new-type-color"
                value={typeForm.color}
                onChange={(e) => setTypeForm({ ...typeForm, color: e.target.value })}
              />
            </label>
            <label>
              size (m)
              <input
                data-testid="new-type-size"
                inputMode="decimal"
                value={typeForm.size}
                onChange={(e) => setTypeForm({ ...typeForm, size: e.target.value })}
              />
            </label>
            <div className="row">
              <button className="primary" data-testid="new-type-add" onClick={() => void addType()}>
                Add type
              </button>
              <button onClick={() => setTypeForm(null)}>Cancel</button>
            </div>
          </div>
        ) : (
          <button className="palette-item" data-testid="palette-new-type" onClick={openTypeForm}>
            + object type
          </button>
        )}
      </section>
      <section>
        <h3>Add an object</h3>
        {model.object_types.length === 0 && <p className="muted">Add an object type first.</p>}
        {model.object_types.map((t) => (
          <button
            key={t.id}
            className="palette-item"
            data-testid={`palette-object-${t.id}`}
            onClick={() => void addObject(t.id)}
            title={`a new ${t.id}, lying at a free position`}
          >
            + <span className="block" style={{ background: t.color }} /> {t.id}
          </button>
        ))}
      </section>
      <section>
        <h3>Objects</h3>
        {model.objects.length === 0 && <p className="muted">No objects yet.</p>}
        {objectChips}
      </section>
    </aside>
  );
}

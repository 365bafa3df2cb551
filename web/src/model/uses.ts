//! What in a model names an element: asked before deleting it, since a deletion leaves those
//! references broken (and the studio's list of problems is far from the button pressed).
import type { ModelView, TemplateInfo } from '../api/types';

/** The operations with a parameter of `kind` naming `id`, by the templates' parameter kinds. */
export function operationsNaming(model: ModelView, templates: readonly TemplateInfo[], kind: 'object' | 'position', id: string): string[] {
  const params = new Map(templates.map((t) => [t.name, new Set(t.params.filter((p) => p.kind === kind).map((p) => p.name))] as const));
  return model.operations.filter((op) => op.params.some(([n, v]) => v === id && params.get(op.template)?.has(n))).map((op) => op.id);
}

/** "a", "a and b", "a, b and 2 more". */
export function listed(ids: readonly string[], most = 3): string {
  const shown = ids.length > most ? [...ids.slice(0, most - 1), `${ids.length - most + 1} more`] : [...ids];
  return shown.length <= 1 ? (shown[0] ?? '') : `${shown.slice(0, -1).join(', ')} and ${shown[shown.length - 1]}`;
}

/**
 * Why deleting a position, an object or an object type needs a second thought: what would
 * be left naming it. Null when nothing does.
 */
export function deletionLeaves(model: ModelView, templates: readonly TemplateInfo[], kind: 'position' | 'object' | 'object_type', id: string): string | null {
  const parts: string[] = [];
  if (kind === 'position') {
    const ops = operationsNaming(model, templates, 'position', id);
    if (ops.length > 0) parts.push(`operation${ops.length === 1 ? '' : 's'} ${listed(ops)} use${ops.length === 1 ? 's' : ''} it`);
    const here = model.objects.filter((o) => o.at === id).map((o) => o.id);
    if (here.length > 0) parts.push(`${listed(here)} ${here.length === 1 ? 'lies' : 'lie'} there`);
  } else if (kind === 'object') {
    const ops = operationsNaming(model, templates, 'object', id);
    if (ops.length > 0) parts.push(`operation${ops.length === 1 ? '' : 's'} ${listed(ops)} move${ops.length === 1 ? 's' : ''} it`);
  } else {
    const objects = model.objects.filter((o) => o.type === id).map((o) => o.id);
    if (objects.length > 0) parts.push(`${listed(objects)} ${objects.length === 1 ? 'is' : 'are'} of this type`);
  }
  return parts.length === 0 ? null : parts.join(', and ');
}

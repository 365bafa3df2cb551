//! File names for new models in the workspace.

/** A new file's name as the workspace wants it: relative, `/`-separated, ending in `.xml`. */
export function modelPath(name: string): string {
  const n = name.trim().replace(/\\/g, '/').replace(/^\/+/, '');
  if (n === '') return '';
  return n.toLowerCase().endsWith('.xml') ? n : `${n}.xml`;
}

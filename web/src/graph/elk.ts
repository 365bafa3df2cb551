//! The elk instance of the page, running in a web worker so a large layout never blocks editing.
import ELK from 'elkjs/lib/elk-api.js';
import workerUrl from 'elkjs/lib/elk-worker.min.js?url';
import type { ElkLike } from './layout';

let instance: ElkLike | null = null;

export function pageElk(): ElkLike {
  if (!instance) instance = new ELK({ workerUrl });
  return instance;
}

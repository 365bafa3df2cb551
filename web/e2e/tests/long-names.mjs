//! E2E 13: long ids in the precedence graph stay inside their boxes: an operation's id and its
//! object's name are cut with an ellipsis, its template stays on one line.
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir, viewStill } from '../lib.mjs';

const LONG = 'bottle-from-the-left-feeder-number-1';

export default async function longNames(ctx) {
  const ws = tempDir('long-names', ctx);
  const xml = readFileSync(path.join(REPO_DIR, 'examples/palletizing.xml'), 'utf8');
  // The object and the operation that moves it, both named so.
  writeFileSync(path.join(ws, 'long.xml'), xml.replaceAll('"bottle-1"', `"${LONG}"`));
  const { page, errors } = await session(ctx, ws, { file: 'long.xml', view: 'editor' });
  await page.waitForSelector(`.react-flow__node[data-id="${LONG}"]`);
  await page.waitForSelector(`${byTestId('auto-layout')}:not([disabled])`);
  await viewStill(page);
  const shot = await screenshot(page, 'long-names');
  const boxes = await page.$$eval(byTestId('op-node'), (nodes) =>
    nodes.map((n) => {
      const b = n.getBoundingClientRect();
      const out = [...n.querySelectorAll('*')]
        .filter((e) => !e.closest('.react-flow__handle'))
        .filter((e) => {
          const r = e.getBoundingClientRect();
          return r.width > 0 && (r.right > b.right + 0.5 || r.left < b.left - 0.5);
        })
        .map((e) => e.className || e.tagName);
      const template = n.querySelector('.op-template')?.getBoundingClientRect().height ?? 0;
      return { op: n.dataset.op, out, template };
    }),
  );
  const long = boxes.find((b) => b.op === LONG);
  assert(long, `the operation ${LONG} is drawn`);
  for (const b of boxes) {
    assert(b.out.length === 0, `${b.op}: ${b.out.join(', ')} run out of its box (see ${shot})`);
    assert(b.template < 20, `${b.op}: its template is on one line (${b.template} px high; see ${shot})`);
  }
  assertNoPageErrors(errors);
}

//! E2E 8: on a graph of more than 120 operations, where React Flow draws only the boxes in
//! view, Tab and Shift+Tab still reach every operation in the model's order: one out of view
//! is brought into view and its box gets the focus; after the last one Tab goes to the edges.
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, flexteam, screenshot, session, tempDir, viewStill } from '../lib.mjs';

const OPS = 130;
/** How many Tabs from the first box: far enough that the box was out of view at the start. */
const STEPS = 20;

/** Where the focus is: a box or an edge of the graph by its id, else the element's tag and test id. */
const focused = (page) =>
  page.evaluate(() => {
    const a = document.activeElement;
    if (a?.classList.contains('react-flow__node')) return `node:${a.dataset.id}`;
    if (a?.classList.contains('react-flow__edge')) return `edge:${a.dataset.id}`;
    return `${a?.tagName}:${a?.dataset.testid ?? ''}`;
  });

/** Whether the box of `id` is drawn and wholly inside the graph's canvas. */
const inView = (page, id) =>
  page.evaluate((id) => {
    const n = document.querySelector(`.react-flow__node[data-id="${CSS.escape(id)}"]`);
    if (!n) return false;
    const c = document.querySelector('.graph-canvas').getBoundingClientRect();
    const b = n.getBoundingClientRect();
    return b.width > 0 && b.left >= c.left && b.right <= c.right && b.top >= c.top && b.bottom <= c.bottom;
  }, id);

/** Waits until the focus is on `want` (a box is focused some frames after the Tab that moved to it). */
async function focusReaches(page, want, what) {
  const ok = await page
    .waitForFunction(
      (want) => {
        const a = document.activeElement;
        return a?.classList.contains('react-flow__node') && `node:${a.dataset.id}` === want;
      },
      want,
      { timeout: 5000 },
    )
    .then(() => true)
    .catch(() => false);
  assert(ok, `${what}: the focus is on ${want}, not on ${await focused(page)}`);
}

export default async function largeGraphTab(ctx) {
  const ws = tempDir('large-tab', ctx);
  // A chain: the model's order runs along the graph, out of the view fitted to its start.
  const in2 = path.join(ws, 'large.IN2');
  const chain = Array.from({ length: OPS - 1 }, (_, i) => `${i + 1},${i + 2}`);
  writeFileSync(in2, [String(OPS), ...Array(OPS).fill('5'), ...chain, '-1,-1', ''].join('\n'));
  const model = path.join(ws, 'large.xml');
  const imported = flexteam(['import', 'salbp', in2, '-o', model]);
  assert(imported.status === 0, `the graph was imported: ${imported.stderr}`);
  const ops = [...readFileSync(model, 'utf8').matchAll(/<operation id="([^"]+)"/g)].map((m) => m[1]);
  assert(ops.length === OPS, `the model has ${OPS} operations: ${ops.length}`);

  const { page, errors } = await session(ctx, ws, { file: 'large.xml', view: 'editor', width: 1280, height: 720 });
  await page.waitForSelector(byTestId('op-node'), { timeout: 60_000 });
  await page.waitForSelector(`${byTestId('auto-layout')}:not([disabled])`, { timeout: 60_000 });
  // The view is fitted to elk's layout once it lands: wait until it stands still.
  await viewStill(page);
  const drawn = await page.locator('.react-flow__node').count();
  assert(drawn < OPS, `only the boxes in view are drawn: ${drawn} of ${OPS} operations (and start, goal)`);
  const target = ops[STEPS];
  assert(await inView(page, ops[0]), `the first box ${ops[0]} is in view at the start`);
  assert(!(await inView(page, target)), `${target} is out of view at the start`);

  // Tab from the first box, one press at a time and then a burst of presses faster than
  // the boxes are drawn: every operation in the model's order, each in view once focused.
  await page.locator(`.react-flow__node[data-id="${ops[0]}"]`).focus();
  const slowly = 5;
  for (let i = 1; i <= slowly; i++) {
    await page.keyboard.press('Tab');
    await focusReaches(page, `node:${ops[i]}`, `Tab ${i} from the first box`);
    assert(await inView(page, ops[i]), `${ops[i]} is in view once focused`);
  }
  for (let i = slowly + 1; i <= STEPS; i++) await page.keyboard.press('Tab');
  await focusReaches(page, `node:${target}`, `${STEPS} Tabs from the first box`);
  assert(await inView(page, target), `${target} is brought into view`);
  await screenshot(page, 'large-graph-tab');

  // Shift+Tab goes back in the model's order.
  await page.keyboard.press('Shift+Tab');
  await focusReaches(page, `node:${ops[STEPS - 1]}`, 'Shift+Tab');
  assert(await inView(page, ops[STEPS - 1]), `${ops[STEPS - 1]} is in view after Shift+Tab`);

  // Shift+Tab from an edge drawn goes to the last operation, far out of view; Tab from
  // there to an edge, drawn now that the view shows the end of the chain.
  await page.locator('.react-flow__edge[tabindex="0"]').first().focus();
  assert((await focused(page)).startsWith('edge:'), `an edge has the focus: ${await focused(page)}`);
  await page.keyboard.press('Shift+Tab');
  await focusReaches(page, `node:${ops.at(-1)}`, 'Shift+Tab from the first edge');
  assert(await inView(page, ops.at(-1)), `${ops.at(-1)} is brought into view`);
  await page.keyboard.press('Tab');
  const after = await focused(page);
  assert(after.startsWith('edge:'), `Tab after the last operation goes to an edge: ${after}`);
  assertNoPageErrors(errors);
}

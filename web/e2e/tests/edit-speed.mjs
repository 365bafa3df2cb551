//! E2E 4: on a generated 500-operation model, the time from an edit to the updated DOM,
//! measured in the browser with performance.now(), averages under 100 ms.
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, flexteam, screenshot, session, tempDir, viewStill } from '../lib.mjs';

const LIMIT_MS = 100;
const PARAM_EDITS = 16;
const ADD_EDITS = 4;

/** In the page, before the app loads: note when each answer of /api/edit arrives. */
function recordAnswers() {
  const fetch0 = window.fetch.bind(window);
  window.__editAnswers = [];
  window.fetch = async (...args) => {
    const r = await fetch0(...args);
    if (String(args[0]).includes('/api/edit')) window.__editAnswers.push(performance.now());
    return r;
  };
}

/** In the page: change the `to` drop-down of the selected operation and wait for its node to show it. */
function timeParamEdit([op, value]) {
  return new Promise((resolve, reject) => {
    const select = document.querySelector('[data-testid="op-form"] [data-testid="param-to"]');
    const node = document.querySelector(`[data-testid="op-node"][data-op="${op}"]`);
    if (!select || !node) return reject(new Error(`no form or node for ${op}`));
    const shows = () => node.querySelector('[data-testid="op-params"]')?.textContent?.includes(value);
    const t0 = performance.now();
    const answers = window.__editAnswers.length;
    const obs = new MutationObserver(() => {
      if (shows()) {
        obs.disconnect();
        const t1 = performance.now();
        resolve({ total: t1 - t0, browser: t1 - (window.__editAnswers[answers] ?? t0) });
      }
    });
    obs.observe(node, { subtree: true, childList: true, characterData: true });
    const setter = Object.getOwnPropertyDescriptor(HTMLSelectElement.prototype, 'value').set;
    setter.call(select, value);
    select.dispatchEvent(new Event('change', { bubbles: true }));
    setTimeout(() => reject(new Error(`${op} did not show ${value} within 5 s`)), 5000);
  });
}

/** In the page: add a pick-and-place from the palette and wait for its node. */
function timeAddEdit(id) {
  return new Promise((resolve, reject) => {
    const button = document.querySelector('[data-testid="palette-op-pick-and-place"]');
    const flow = document.querySelector('[data-testid="graph"]');
    const sel = `[data-testid="op-node"][data-op="${id}"]`;
    const t0 = performance.now();
    const answers = window.__editAnswers.length;
    const obs = new MutationObserver(() => {
      if (document.querySelector(sel)) {
        obs.disconnect();
        const t1 = performance.now();
        resolve({ total: t1 - t0, browser: t1 - (window.__editAnswers[answers] ?? t0) });
      }
    });
    obs.observe(flow, { subtree: true, childList: true });
    button.click();
    setTimeout(() => reject(new Error(`${id} did not appear within 5 s`)), 5000);
  });
}

export default async function editSpeed(ctx) {
  const ws = tempDir('speed', ctx);
  const gen = flexteam(['new', 'palletizing', '--bottles', '250', '-o', path.join(ws, 'p500.xml')]);
  assert(gen.status === 0, `flexteam new: ${gen.stderr}`);
  const { page, errors } = await session(ctx, ws, { file: 'p500.xml', view: 'editor', init: recordAnswers });
  await page.waitForSelector(byTestId('op-node'), { timeout: 60_000 });
  await page.waitForFunction(() => !document.querySelector('[data-testid="auto-layout"]')?.disabled, null, { timeout: 60_000 });
  const total = await page.$eval(byTestId('validity'), (e) => e.getAttribute('title'));

  // The view is fitted to the layout once the nodes stand at their places: wait for it.
  // Fitting keeps the boxes readable, so it shows only the start of this graph: zoom out
  // until all 500 nodes are drawn, the hardest case. The node edited is one drawn wholly
  // inside the graph, where a user can click it.
  await viewStill(page);
  const graph = await page.locator(byTestId('graph')).boundingBox();
  await page.mouse.move(graph.x + graph.width / 2, graph.y + graph.height / 2);
  const drawn = () => page.locator(byTestId('op-node')).count();
  for (let i = 0; i < 40 && (await drawn()) < 500; i++) {
    await page.mouse.wheel(0, 250);
    await page.waitForTimeout(50);
  }
  assert((await drawn()) === 500, `zooming out draws all 500 nodes: ${await drawn()}`);
  const found = await page.waitForFunction(() => {
    const area = document.querySelector('[data-testid="graph"]').getBoundingClientRect();
    const inside = (r) => r.left > area.left + 10 && r.right < area.right - 10 && r.top > area.top + 60 && r.bottom < area.bottom - 10;
    const nodes = [...document.querySelectorAll('[data-testid="op-node"]')].filter((n) => inside(n.getBoundingClientRect()));
    const bottle = nodes.find((n) => n.dataset.op.startsWith('bottle-'));
    return (bottle ?? nodes[0])?.dataset.op ?? null;
  }, null, { timeout: 30_000 }).catch(() => null);
  const id = found ? await found.jsonValue() : null;
  assert(id, 'an operation node is in view');
  const node = page.locator(`${byTestId('op-node')}[data-op="${id}"]`);
  await node.click();
  await page.waitForSelector(`${byTestId('op-form')}[data-op="${id}"]`);
  const original = await page.inputValue(`${byTestId('op-form')} ${byTestId('param-to')}`);
  const other = original === 'pallet-2' ? 'pallet-3' : 'pallet-2';
  const paramEdits = async (n) => {
    const out = [];
    for (let i = 0; i < n; i++) out.push(await page.evaluate(timeParamEdit, [id, i % 2 === 0 ? other : original]));
    return out;
  };
  const avg = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
  const report = (label, times) => {
    const mean = avg(times.map((t) => t.total));
    console.log(
      `     ${label}: ${times.length} edits, mean ${mean.toFixed(1)} ms ` +
        `(${avg(times.map((t) => t.browser)).toFixed(1)} ms of it in the browser after the server answered), ` +
        `max ${Math.max(...times.map((t) => t.total)).toFixed(1)} ms [${times.map((t) => t.total.toFixed(0)).join(' ')}]`,
    );
    return mean;
  };

  // The whole graph in view (every node drawn, as blocks): the hardest case, reported.
  report(`whole 500-operation graph in view (${total})`, await paramEdits(PARAM_EDITS / 2));
  await screenshot(page, 'edit-speed-overview');

  // Working the way a user does: zoomed in on the operation until its text is readable.
  const box = await node.boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  for (let i = 0; i < 40 && (await page.locator('.op-node.compact').count()) > 0; i++) {
    await page.mouse.wheel(0, -250);
    await page.waitForTimeout(50);
  }
  assert((await page.locator('.op-node.compact').count()) === 0, 'zooming in shows the nodes in full');
  const times = await paramEdits(PARAM_EDITS);
  for (let i = 0; i < ADD_EDITS; i++) times.push(await page.evaluate(timeAddEdit, `place-${i + 1}`));
  const mean = report('zoomed in to read the nodes, parameter changes and new operations', times);
  await screenshot(page, 'edit-speed');
  assert(mean < LIMIT_MS, `mean time per edit ${mean.toFixed(1)} ms is not under ${LIMIT_MS} ms`);
  assertNoPageErrors(errors);
}

//! E2E 1: from an empty workspace, build a two-object, two-operation, one-edge model through
//! the UI alone, undo and redo the edge, save it, and `flexteam check` the saved file.
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { assert, byTestId, centre, drag, flexteam, screenshot, session, settled, tableToClient, tempDir, waitValid, assertNoPageErrors } from '../lib.mjs';

const POSITIONS = [
  { x: 0.35, y: -0.25 },
  { x: 0.35, y: 0.25 },
  { x: 0.45, y: -0.1 },
  { x: 0.45, y: 0.1 },
];

async function addPositions(page) {
  await page.click(byTestId('tab-workcell'));
  await page.click(byTestId('mode-add-position'));
  for (let i = 0; i < POSITIONS.length; i++) {
    const p = POSITIONS[i];
    const at = await tableToClient(page, byTestId('cell-svg'), p.x, p.y);
    await page.mouse.click(at.x, at.y);
    await page.waitForSelector(`${byTestId('cell-position')}[data-position="pos-${i + 1}"]`);
  }
  const xs = await page.$$eval(byTestId('cell-position'), (els) => els.map((e) => [e.dataset.position, Number(e.dataset.x), Number(e.dataset.y)]));
  assert(xs.length === 4, `4 positions expected, got ${JSON.stringify(xs)}`);
  for (let i = 0; i < 4; i++) {
    const [, x, y] = xs[i];
    assert(Math.abs(x - POSITIONS[i].x) < 0.006 && Math.abs(y - POSITIONS[i].y) < 0.006, `pos-${i + 1} at ${x}, ${y}`);
  }
  await screenshot(page, 'build-model-workcell');
}

async function setParam(page, name, value) {
  const sel = page.locator(`${byTestId('op-form')} ${byTestId(`param-${name}`)}`);
  await sel.selectOption(value);
  await page.waitForFunction(
    ([n, v]) => document.querySelector(`[data-testid="op-form"] [data-testid="param-${n}"]`)?.value === v,
    [name, value],
  );
}

async function addOperation(page, id, object, to) {
  await page.click(byTestId('palette-op-pick-and-place'));
  await page.waitForSelector(`${byTestId('op-form')}[data-op="${id}"]`);
  await setParam(page, 'object', object);
  await setParam(page, 'to', to);
  // Choosing the object filled in where it lies.
  const from = await page.inputValue(`${byTestId('op-form')} ${byTestId('param-from')}`);
  return from;
}

export default async function buildModel(ctx) {
  const ws = tempDir('build', ctx);
  const { page, errors } = await session(ctx, ws);

  await page.waitForSelector(byTestId('files'));
  await page.fill(byTestId('new-file-name'), 'two-step');
  await page.selectOption(byTestId('new-file-from'), 'empty');
  await page.click(byTestId('new-file-create'));
  await page.waitForSelector(byTestId('editor'));
  assert((await page.textContent(byTestId('file-name')))?.includes('two-step.xml'), 'the new file is open');

  await addPositions(page);

  await page.click(byTestId('tab-editor'));
  for (let i = 0; i < 2; i++) {
    await page.click(byTestId('palette-new-type'));
    await page.click(byTestId('new-type-add'));
    await page.waitForSelector(`${byTestId('object-type-item')}[data-type="part-${i + 1}"]`);
  }
  await page.click(byTestId('palette-object-part-1'));
  await page.waitForSelector(`${byTestId('object-item')}[data-object="part-1-1"]`);
  await page.click(byTestId('palette-object-part-2'));
  await page.waitForSelector(`${byTestId('object-item')}[data-object="part-2-1"]`);

  const from1 = await addOperation(page, 'place-1', 'part-1-1', 'pos-3');
  const from2 = await addOperation(page, 'place-2', 'part-2-1', 'pos-4');
  assert(from1 === 'pos-1' && from2 === 'pos-2', `from filled in as pos-1 and pos-2, got ${from1}, ${from2}`);
  await waitValid(page, true);

  // The edge: drag from place-1's output handle to place-2's input handle, both in view.
  await page.click(byTestId('fit-view'));
  const outSel = `${byTestId('op-node')}[data-op="place-1"] ${byTestId('handle-out')}`;
  const intoSel = `${byTestId('op-node')}[data-op="place-2"] ${byTestId('handle-in')}`;
  await settled(page, [outSel, intoSel]);
  const out = await centre(page, outSel);
  const into = await centre(page, intoSel);
  await drag(page, out, into, 20);
  const edge = '[data-testid="rf__edge-edge:place-1->place-2"]';
  await page.waitForSelector(edge, { state: 'attached', timeout: 10_000 });

  await page.click(byTestId('undo'));
  await page.waitForSelector(edge, { state: 'detached' });
  await page.keyboard.press('Control+Shift+Z');
  await page.waitForSelector(edge, { state: 'attached' });
  await waitValid(page, true);
  assert(await page.isVisible(byTestId('unsaved-marker')), 'the unsaved-changes marker shows before saving');
  await screenshot(page, 'build-model-editor');

  await page.click(byTestId('save'));
  await page.waitForSelector(byTestId('unsaved-marker'), { state: 'detached' });
  const file = path.join(ws, 'two-step.xml');
  const text = readFileSync(file, 'utf8');
  const count = (re) => (text.match(re) ?? []).length;
  assert(count(/<object\s/g) === 2, `2 objects in the saved file:\n${text}`);
  assert(count(/<operation\s/g) === 2, `2 operations in the saved file:\n${text}`);
  assert(count(/<edge\s/g) === 1, `1 edge in the saved file:\n${text}`);
  const check = flexteam(['check', file]);
  assert(check.status === 0, `flexteam check exits 0 on the saved file, got ${check.status}:\n${check.stdout}${check.stderr}\n${text}`);
  await screenshot(page, 'build-model-saved');
  assertNoPageErrors(errors);
}

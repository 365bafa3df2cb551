//! E2E 7: two positions on one spot: the lower one is reached from the keyboard through the
//! panel, and with the mouse by clicking the spot again, then dragged off; the saved file has
//! that one moved and the other where it was.
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, centre, drag, screenshot, session, tempDir, waitValid } from '../lib.mjs';

const MODEL = `<?xml version="1.0" encoding="UTF-8"?>
<!-- Two positions on one spot, as after one was typed in where another already was. -->
<task name="overlap" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="lower" x="0.45" y="0.10"/>
    <position id="upper" x="0.45" y="0.10"/>
    <position id="beside" x="0.45" y="-0.15"/>
  </workcell>
  <object-types>
    <object-type id="part" color="#2f6fd0" size="0.05"/>
  </object-types>
  <objects>
    <object id="part-1" type="part" at="beside"/>
  </objects>
  <operations>
  </operations>
</task>
`;

const svg = byTestId('cell-svg');
const square = (id) => `${svg} ${byTestId('cell-position')}[data-position="${id}"]`;
const form = (id) => `${byTestId('position-form')}[data-position="${id}"]`;

/** Which of the two is drawn last, on top: the one a press on the spot reaches. */
const onTop = (page) =>
  page.$$eval(`${svg} ${byTestId('cell-position')}`, (els) => els.map((e) => e.dataset.position).filter((id) => id === 'lower' || id === 'upper').pop());

export default async function overlappingPositions(ctx) {
  const ws = tempDir('overlap', ctx);
  const file = path.join(ws, 'overlap.xml');
  writeFileSync(file, MODEL);
  const { page, errors } = await session(ctx, ws, { file: 'overlap.xml', view: 'workcell' });
  await page.waitForSelector(byTestId('workcell'));
  await waitValid(page, true);
  assert((await onTop(page)) === 'upper', 'upper, later in the file, is drawn over lower');
  const hint = await page.textContent(`${square('upper')} title`);
  assert(hint?.includes('Overlaps lower'), `upper's tooltip names lower under it: ${JSON.stringify(hint)}`);

  // From the keyboard: the panel's list of positions, then the one the selected one overlaps.
  await page.focus(`${byTestId('cell-position-item')}[data-position="upper"]`);
  await page.keyboard.press('Enter');
  await page.waitForSelector(form('upper'));
  await page.focus(`${byTestId('position-overlap')}[data-position="lower"]`);
  await page.keyboard.press('Enter');
  await page.waitForSelector(form('lower'));
  assert((await onTop(page)) === 'lower', 'the selected lower is drawn on top');
  await screenshot(page, 'overlapping-positions-keyboard');

  // With the mouse, from nothing selected: a click takes the top one, a click again the next one down.
  const empty = await centre(page, byTestId('cell-robot'));
  await page.mouse.click(empty.x + 150, empty.y - 40);
  await page.waitForSelector(byTestId('cell-position-list'));
  const spot = await centre(page, `${square('upper')} rect`);
  await page.mouse.click(spot.x, spot.y);
  await page.waitForSelector(form('upper'));
  await page.mouse.click(spot.x, spot.y);
  await page.waitForSelector(form('lower'));
  assert((await onTop(page)) === 'lower', 'lower, selected by the second click, is drawn on top');

  // Dragged from the same spot, lower leaves; upper stays.
  await drag(page, spot, { x: spot.x + 120, y: spot.y });
  await page.waitForFunction((sel) => Number(document.querySelector(sel)?.dataset.y) < 0.09, square('lower'));
  const at = (id) => page.$eval(square(id), (e) => [Number(e.dataset.x), Number(e.dataset.y)]);
  const [lx, ly] = await at('lower');
  const [ux, uy] = await at('upper');
  assert(Math.abs(lx - 0.45) < 0.006 && ly < 0.09, `lower moved to the right (smaller y): ${lx}, ${ly}`);
  assert(ux === 0.45 && uy === 0.1, `upper stayed at 0.45, 0.1: ${ux}, ${uy}`);
  await page.waitForSelector(form('lower'));
  await screenshot(page, 'overlapping-positions-dragged');

  await page.click(byTestId('save'));
  await page.waitForSelector(byTestId('unsaved-marker'), { state: 'detached' });
  const text = readFileSync(file, 'utf8');
  const saved = (id) => {
    const m = new RegExp(`<position id="${id}" x="([-0-9.]+)" y="([-0-9.]+)"`).exec(text);
    assert(m, `${id} in the saved file:\n${text}`);
    return [Number(m[1]), Number(m[2])];
  };
  const [sx, sy] = saved('lower');
  assert(Math.abs(sx - lx) < 1e-9 && Math.abs(sy - ly) < 1e-9, `lower saved where it was dragged (${lx}, ${ly}): ${sx}, ${sy}`);
  const [tx, ty] = saved('upper');
  assert(tx === 0.45 && ty === 0.1, `upper saved unmoved: ${tx}, ${ty}`);
  assertNoPageErrors(errors);
}

//! E2E 3: goal-state mode on a small stacking task: drag two objects onto one position,
//! propose the operations, apply them, and check the operations, the edge and the model.
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { apiGet, assert, assertNoPageErrors, byTestId, centre, drag, flexteam, screenshot, session, tempDir, waitValid } from '../lib.mjs';

const MODEL = `<?xml version="1.0" encoding="UTF-8"?>
<!-- A plate and a cup wait on the table; the cup must end up on the plate at the fixture. -->
<task name="stacking" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="plate-in" x="0.40" y="-0.20"/>
    <position id="cup-in" x="0.40" y="0.20"/>
    <position id="fixture" x="0.55" y="0.00"/>
  </workcell>
  <object-types>
    <object-type id="plate" color="#2f6fd0" size="0.07"/>
    <object-type id="cup" color="#f0f0f0" size="0.05"/>
  </object-types>
  <objects>
    <object id="plate-1" type="plate" at="plate-in"/>
    <object id="cup-1" type="cup" at="cup-in"/>
  </objects>
  <operations>
  </operations>
</task>
`;

const piece = (id) => `${byTestId('cell-svg')} ${byTestId('cell-object')}[data-object="${id}"]`;
const place = (id) => `${byTestId('cell-svg')} ${byTestId('cell-position')}[data-position="${id}"]`;

export default async function goalState(ctx) {
  const ws = tempDir('goal', ctx);
  writeFileSync(path.join(ws, 'stacking.xml'), MODEL);
  const { studio, page, errors } = await session(ctx, ws, { file: 'stacking.xml', view: 'workcell' });

  await page.waitForSelector(byTestId('workcell'));
  await page.click(byTestId('mode-goal'));
  await drag(page, await centre(page, piece('plate-1')), await centre(page, place('fixture')));
  await page.waitForSelector(`${byTestId('goal-move')}[data-object="plate-1"]`);
  await drag(page, await centre(page, piece('cup-1')), await centre(page, place('fixture')));
  await page.waitForSelector(`${byTestId('goal-move')}[data-object="cup-1"]`);
  const levels = await page.$$eval(`${byTestId('cell-svg')} ${byTestId('cell-object')}`, (els) =>
    Object.fromEntries(els.map((e) => [e.dataset.object, `${e.dataset.position}/${e.dataset.level}`])),
  );
  assert(levels['plate-1'] === 'fixture/0' && levels['cup-1'] === 'fixture/1', `goal drawn as plate under cup: ${JSON.stringify(levels)}`);

  await page.click(byTestId('propose-operations'));
  await page.waitForSelector(byTestId('proposal'));
  const kinds = await page.$$eval(byTestId('proposal-item'), (els) => els.map((e) => e.dataset.kind));
  assert(kinds.filter((k) => k === 'add_operation').length === 2, `2 operations proposed: ${kinds}`);
  assert(kinds.filter((k) => k === 'add_edge').length === 1, `1 edge proposed: ${kinds}`);
  await screenshot(page, 'goal-state-proposal');
  await page.click(byTestId('apply-proposal'));
  await waitValid(page, true);

  // The model now has both operations and the stacking edge: plate first, then cup.
  const unsaved = await apiGet(studio.url, '/api/workspace');
  assert(unsaved.files.some((f) => f.path === 'stacking.xml'), 'the model is in the workspace');
  await page.click(byTestId('tab-editor'));
  await page.waitForSelector(byTestId('op-node'));
  const ops = await page.$$eval(byTestId('op-node'), (els) => els.map((e) => [e.dataset.op, e.textContent]));
  assert(ops.length === 2, `2 operation nodes, got ${JSON.stringify(ops)}`);
  const plateOp = ops.find(([, t]) => t.includes('plate-1'))?.[0];
  const cupOp = ops.find(([, t]) => t.includes('cup-1'))?.[0];
  assert(plateOp && cupOp, `an operation for each object: ${JSON.stringify(ops)}`);
  await page.waitForSelector(`[data-testid="rf__edge-edge:${plateOp}->${cupOp}"]`, { state: 'attached' });
  await screenshot(page, 'goal-state-editor');

  await page.click(byTestId('save'));
  await page.waitForSelector(byTestId('unsaved-marker'), { state: 'detached' });
  const check = flexteam(['check', path.join(ws, 'stacking.xml')]);
  assert(check.status === 0, `flexteam check accepts the derived model:\n${check.stdout}${check.stderr}`);

  // Now the cup stays on the plate: the plate cannot be taken from under it, and the drag
  // says so at once (the derivation's own answer) instead of the proposal refusing later.
  await page.click(byTestId('tab-workcell'));
  await page.waitForSelector(byTestId('workcell'));
  await page.click(byTestId('mode-goal'));
  const plate = await page.locator(piece('plate-1')).boundingBox();
  assert(plate, 'plate-1 is drawn');
  // Its bottom left corner shows from under the cup, which is drawn up and to the right.
  await drag(page, { x: plate.x + 3, y: plate.y + plate.height - 3 }, await centre(page, place('plate-in')));
  await page.waitForSelector(`${byTestId('notice')}:has-text("plate-1 cannot be moved anywhere in this goal")`);
  const said = await page.textContent(byTestId('notice'));
  assert(/`cup-1` ends at `[^`]+`, where it already lies/.test(said), `the notice says why: ${said}`);
  assert((await page.$$(byTestId('goal-move'))).length === 0, 'the refused drag moved nothing');
  // From then on the plate is marked as held down.
  await page.waitForSelector(`${piece('plate-1')}[data-stuck="true"]`);

  // Arranging the cup onto the plate's start place breaks both operations: the workcell says
  // so itself, and marks the place where the cup's operation still picks it up.
  await page.click(byTestId('mode-select'));
  await drag(page, await centre(page, piece('cup-1')), await centre(page, place('plate-in')));
  await page.waitForSelector(byTestId('cell-problem-count'));
  await page.waitForSelector(`${byTestId('cell-problem')}[data-position="cup-in"]`);
  await page.waitForSelector(`${byTestId('cell-svg')} ${byTestId('problem-badge')}[data-of="position:cup-in"]`);
  await screenshot(page, 'goal-state-cell-problems');
  assertNoPageErrors(errors);
}

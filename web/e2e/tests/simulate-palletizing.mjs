//! E2E 2: open examples/palletizing.xml, simulate it with one human, play the replay to the
//! end, and check in the workcell SVG that every object is at its goal.
import { copyFileSync } from 'node:fs';
import path from 'node:path';
import { apiGet, assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir } from '../lib.mjs';

export default async function simulatePalletizing(ctx) {
  const ws = tempDir('sim', ctx);
  copyFileSync(path.join(REPO_DIR, 'examples/palletizing.xml'), path.join(ws, 'palletizing.xml'));
  const { studio, page, errors } = await session(ctx, ws, { file: 'palletizing.xml', view: 'simulation' });

  await page.waitForSelector(byTestId('simulation'));
  await page.fill(byTestId('sim-humans'), '1');
  await page.click(byTestId('sim-run'));
  await page.waitForSelector(byTestId('player'), { timeout: 60_000 });
  await page.waitForSelector(byTestId('gantt-bar'));
  await page.selectOption(byTestId('replay-speed'), '20');
  await page.click(byTestId('replay-play'));
  // Mid-run: the picture of the replay while things move.
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="replay-time"]')?.dataset.t) > 6);
  await screenshot(page, 'simulate-palletizing-playing');
  await page.waitForSelector(`${byTestId('replay-time')}[data-end="true"]`, { timeout: 60_000 });

  const doc = await apiGet(studio.url, '/api/files/palletizing.xml');
  const goal = doc.model.goal;
  assert(goal.length === 4, `the palletizing goal has 4 stacks, got ${JSON.stringify(goal)}`);
  const drawn = await page.$$eval(`${byTestId('replay-svg')} ${byTestId('cell-object')}`, (els) =>
    els.map((e) => ({ object: e.dataset.object, position: e.dataset.position, level: e.dataset.level, held: e.dataset.heldBy })),
  );
  const byObject = new Map(drawn.map((d) => [d.object, d]));
  for (const g of goal) {
    g.stack.forEach((object, level) => {
      const d = byObject.get(object);
      assert(d, `${object} is drawn in the final frame`);
      assert(!d.held, `${object} is not held at the end`);
      assert(d.position === g.position && d.level === String(level), `${object} at ${g.position} level ${level}, drawn at ${d.position} level ${d.level}`);
    });
  }
  assert(drawn.length === doc.model.objects.length, `every object drawn once (${drawn.length} of ${doc.model.objects.length})`);
  assert((await page.getAttribute(byTestId('replay-goal'), 'data-reached')) === 'true', 'the replay says the goal is reached');
  const outcome = await page.textContent(byTestId('metric-outcome'));
  assert(outcome?.startsWith('completed'), `the run completed: ${outcome}`);
  await screenshot(page, 'simulate-palletizing-end');
  assertNoPageErrors(errors);
}

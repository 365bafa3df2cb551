//! E2E 5: `flexteam run` executes palletizing in a fast virtual cell and journals it; the
//! studio's Runs page lists that run and, chosen, shows its events and operation states
//! (and the replay when the journal holds the virtual cell's trace, its robot named as the
//! cell file names it and its controls on a 1280×720 screen); a run it does not hold is
//! said to be missing.
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { apiGet, assert, assertNoPageErrors, byTestId, flexteam, pageUrl, REPO_DIR, screenshot, session, tempDir } from '../lib.mjs';

export default async function runsPage(ctx) {
  const dir = tempDir('runs', ctx);
  const journal = path.join(dir, 'runs.sqlite');
  // A port of its own, so that a run elsewhere on the default port does not meet this one.
  const port = 20000 + Math.floor(Math.random() * 20000);
  const cell = path.join(dir, 'cell.toml');
  writeFileSync(
    cell,
    [
      'name = "e2e-runs"',
      'robots = ["r1"]',
      'strategy = "memory"',
      '[network]',
      `listen = ["tcp/127.0.0.1:${port}"]`,
      `connect = ["tcp/127.0.0.1:${port}"]`,
      'peer_listen = ["tcp/127.0.0.1:0"]',
      '[virtual]',
      'humans = 1',
      'seed = 1',
      'speed = 20.0',
      'agents = "spawn"',
      '',
    ].join('\n'),
  );
  // A synchronous child blocks the runner's own timeout: give it one of its own.
  const ran = flexteam(['run', path.join(REPO_DIR, 'examples/palletizing.xml'), '--cell', cell, '--journal', journal], 120_000);
  assert(ran.status === 0, `flexteam run failed (${ran.status}):\n${ran.stderr}`);

  const ws = tempDir('runs-ws', ctx);
  const { studio, page, errors } = await session(ctx, ws, { view: 'runs', args: ['--journal', journal] });
  const runs = await apiGet(studio.url, '/api/runs');
  assert(runs.length === 1 && runs[0].status === 'completed', `one completed run: ${JSON.stringify(runs)}`);

  await page.waitForSelector(byTestId('run-row'));
  const row = await page.textContent(byTestId('run-row'));
  assert(row?.includes('e2e-runs') && row.includes('8/8') && row.includes('completed'), `the row shows cell, ops and status: ${row}`);
  await page.click(byTestId('run-row'));
  await page.waitForSelector(byTestId('run-detail'));
  const states = await page.$$eval(`${byTestId('run-ops')} ${byTestId('run-op')}`, (els) => els.map((e) => e.dataset.state));
  assert(states.length === 8 && states.every((s) => s === 'done'), `every operation done: ${states}`);
  const events = await page.$$eval(`${byTestId('run-events')} li`, (els) => els.length);
  assert(events === runs[0].events, `every event listed (${events} of ${runs[0].events})`);
  const detail = await apiGet(studio.url, `/api/runs/${runs[0].id}`);
  const replay = await page.getAttribute(byTestId('run-detail'), 'data-replay');
  assert(replay === String(detail.trace.length > 0), `the replay is shown exactly when there is a trace (${detail.trace.length} lines)`);
  if (detail.trace.length > 0) await page.waitForSelector(byTestId('player'));
  await screenshot(page, 'runs-page');
  if (detail.trace.length > 0) {
    // The cell file's r1, as in the events and the Gantt chart, not the model's robot-1.
    const names = await page.$$eval(byTestId('cell-robot'), (els) => els.map((e) => e.textContent));
    assert(names.length === 1 && names[0] === 'r1', `the robot is drawn under the cell file's name r1: ${names}`);
    await page.setViewportSize({ width: 1280, height: 720 });
    const box = await page.locator(byTestId('replay-controls')).boundingBox();
    assert(box && box.y >= 0 && box.y + box.height <= 720, `the replay's controls show without scrolling at 1280×720: ${JSON.stringify(box)}`);
    await screenshot(page, 'runs-page-1280x720');
  }

  // The address names a run the journal does not hold: said so, with no reload that cannot work.
  const absent = runs[0].id + 100;
  await page.goto(pageUrl(studio.url, { view: `runs?run=${absent}` }));
  await page.reload();
  await page.waitForSelector(byTestId('run-missing'));
  const missing = await page.textContent(byTestId('run-missing'));
  assert(missing?.includes(`There is no run ${absent} in this journal`), `the missing run is named: ${missing}`);
  assert((await page.$(byTestId('run-reload'))) === null, `no "Reload run ${absent}" button`);
  assert((await page.$(byTestId('runs-error'))) === null, 'a missing run is not an error');
  assertNoPageErrors(errors);
}

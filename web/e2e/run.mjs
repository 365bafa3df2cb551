//! Runs the studio's end-to-end tests in order (or those named on the command line) and
//! prints "N passed, N failed"; exits 1 when any failed.
import { existsSync } from 'node:fs';
import { BIN, screenshot, SHOTS, WEB_DIST } from './lib.mjs';
import buildModel from './tests/build-model.mjs';
import simulatePalletizing from './tests/simulate-palletizing.mjs';
import goalState from './tests/goal-state.mjs';
import editSpeed from './tests/edit-speed.mjs';
import runsPage from './tests/runs-page.mjs';
import keyboardAndViews from './tests/keyboard-and-views.mjs';
import overlappingPositions from './tests/overlapping-positions.mjs';
import largeGraphTab from './tests/large-graph-tab.mjs';
import changedOnDisk from './tests/changed-on-disk.mjs';
import duplicateIds from './tests/duplicate-ids.mjs';
import windowFit from './tests/window-fit.mjs';
import noticePlace from './tests/notice-place.mjs';
import longNames from './tests/long-names.mjs';

const TESTS = [
  ['build-model', buildModel],
  ['simulate-palletizing', simulatePalletizing],
  ['goal-state', goalState],
  ['edit-speed', editSpeed],
  ['runs-page', runsPage],
  ['keyboard-and-views', keyboardAndViews],
  ['overlapping-positions', overlappingPositions],
  ['large-graph-tab', largeGraphTab],
  ['changed-on-disk', changedOnDisk],
  ['duplicate-ids', duplicateIds],
  ['window-fit', windowFit],
  ['notice-place', noticePlace],
  ['long-names', longNames],
];
const TIMEOUT_MS = 180_000;

if (!existsSync(BIN)) {
  console.error(`error: ${BIN} does not exist: build it (cargo build --bin flexteam) or set FLEXTEAM_BIN`);
  process.exit(2);
}
if (WEB_DIST && !existsSync(`${WEB_DIST}/index.html`)) {
  console.error(`error: FLEXTEAM_WEB_DIST: ${WEB_DIST} has no index.html: build it (npx vite build --outDir ${WEB_DIST})`);
  process.exit(2);
}
if (WEB_DIST) console.log(`the web app from ${WEB_DIST}, not the one ${BIN} embeds`);

const wanted = process.argv.slice(2);
const chosen = TESTS.filter(([name]) => wanted.length === 0 || wanted.includes(name));
let passed = 0;
let failed = 0;
for (const [name, test] of chosen) {
  const started = Date.now();
  const ctx = { name, cleanups: [], page: null };
  let timer;
  try {
    await Promise.race([
      test(ctx),
      new Promise((_, reject) => {
        timer = setTimeout(() => reject(new Error(`timed out after ${TIMEOUT_MS / 1000} s`)), TIMEOUT_MS);
      }),
    ]);
    passed++;
    console.log(`ok   ${name} (${((Date.now() - started) / 1000).toFixed(1)} s)`);
  } catch (e) {
    failed++;
    console.log(`FAIL ${name}: ${e instanceof Error ? e.message : String(e)}`);
    if (ctx.page) {
      try {
        console.log(`     screenshot: ${await screenshot(ctx.page, `${name}-failure`)}`);
      } catch {
        // the page may be gone with the browser
      }
    }
  } finally {
    clearTimeout(timer);
    for (const c of ctx.cleanups.reverse()) {
      try {
        await c();
      } catch {
        // a cleanup failing must not hide the test's own result
      }
    }
  }
}
console.log(`screenshots in ${SHOTS}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed > 0 ? 1 : 0);

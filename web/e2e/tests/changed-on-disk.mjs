//! E2E 9: a file saved by another tab or program since it was opened is never overwritten
//! unasked. Two tabs edit one model: the second save asks, and "Reload from disk" shows
//! the first tab's change. An unedited model shows a change made on disk when the studio
//! is looked at again.
import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir } from '../lib.mjs';

/** Clicks an empty spot of the graph (shows the task's form) and types a task name. */
async function rename(page, name) {
  const pane = await page.locator('.react-flow__pane').boundingBox();
  await page.mouse.click(pane.x + pane.width - 30, pane.y + pane.height - 30);
  await page.waitForSelector(byTestId('task-form'));
  await page.fill(byTestId('task-name'), name);
  await page.keyboard.press('Enter');
  await page.waitForSelector(byTestId('unsaved-marker'));
}

const noticeSays = (page, re) =>
  page.waitForFunction((src) => new RegExp(src).test(document.querySelector('[data-testid="notice"]')?.textContent ?? ''), re.source);

export default async function changedOnDisk(ctx) {
  const ws = tempDir('disk', ctx);
  const file = path.join(ws, 'palletizing.xml');
  copyFileSync(path.join(REPO_DIR, 'examples', 'palletizing.xml'), file);
  const { page: a, errors } = await session(ctx, ws, { file: 'palletizing.xml', view: 'editor' });
  const b = await a.context().newPage();
  await b.goto(a.url());
  for (const p of [a, b]) await p.waitForSelector(byTestId('op-node'));

  // Tab B has an edit it has not saved when tab A saves.
  await b.bringToFront();
  await rename(b, 'saved-in-tab-b');
  await a.bringToFront();
  await rename(a, 'saved-in-tab-a');
  await a.keyboard.press('Control+s');
  await noticeSays(a, /Saved palletizing\.xml/);
  assert(readFileSync(file, 'utf8').includes('name="saved-in-tab-a"'), 'tab A saved');

  // Looked at again, tab B says so; saving asks instead of overwriting tab A's save.
  await b.bringToFront();
  await b.evaluate(() => window.dispatchEvent(new Event('focus')));
  await noticeSays(b, /changed on disk by another tab or program/);
  await b.keyboard.press('Control+s');
  await b.waitForSelector(byTestId('dialog'));
  const asked = await b.textContent(byTestId('dialog'));
  assert(/palletizing\.xml changed on disk/.test(asked ?? ''), `the dialog says why: ${asked}`);
  assert(readFileSync(file, 'utf8').includes('name="saved-in-tab-a"'), "tab A's save is still on disk");
  await screenshot(b, 'changed-on-disk-asked');
  await b.click(byTestId('dialog-alternative'));
  await b.waitForSelector(byTestId('unsaved-marker'), { state: 'detached' });
  await b.waitForSelector(byTestId('task-form'));
  const shown = await b.inputValue(byTestId('task-name'));
  assert(shown === 'saved-in-tab-a', `Reload from disk shows tab A's save: ${shown}`);

  // Tab B overwrites on purpose: asked again after a new edit, it chooses Overwrite.
  writeFileSync(file, readFileSync(file, 'utf8').replace('<operations>', '<operations>\n    <!-- from another program -->'));
  await rename(b, 'overwritten-by-tab-b');
  await b.keyboard.press('Control+s');
  await b.waitForSelector(byTestId('dialog'));
  await b.click(byTestId('dialog-confirm'));
  await noticeSays(b, /Saved palletizing\.xml/);
  const overwritten = readFileSync(file, 'utf8');
  assert(overwritten.includes('name="overwritten-by-tab-b"'), 'Overwrite wrote tab B');
  assert(readFileSync(`${file}.bak`, 'utf8').includes('from another program'), 'the overwritten version is the .bak');

  // Tab A has nothing unsaved: looked at again, it shows the version on disk.
  await a.bringToFront();
  await a.evaluate(() => window.dispatchEvent(new Event('focus')));
  await noticeSays(a, /changed on disk; this is the new version/);
  await a.waitForFunction(
    () => (document.querySelector('[data-testid="task-name"]')?.value ?? '') === 'overwritten-by-tab-b',
  );
  assertNoPageErrors(errors.filter((e) => !/409/.test(e)));
}

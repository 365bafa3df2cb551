//! E2E 6: what a keyboard user and a returning user rely on, each a regression: Tab through
//! the graph's boxes before its edges, an operation opened from the keyboard, Ctrl+Z after a
//! drop-down, renaming it, Ctrl+S from a field, the Back button, the workcell holding still while
//! positions are added, a replay marked stale by an edit, Tab after Delete, saving a model with errors, and Fit
//! on a long chain keeping its boxes readable.
import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, flexteam, pageUrl, REPO_DIR, screenshot, session, tempDir, waitValid } from '../lib.mjs';

/** Where the focus is: a box or an edge of the graph by its id, else the element's tag and label. */
const focused = (page) =>
  page.evaluate(() => {
    const a = document.activeElement;
    if (a?.classList.contains('react-flow__node')) return `node:${a.dataset.id}`;
    if (a?.classList.contains('react-flow__edge')) return `edge:${a.dataset.id}`;
    if (a?.closest('.react-flow__attribution')) return 'attribution';
    return `${a?.tagName}:${a?.dataset.testid ?? a?.getAttribute('aria-label') ?? ''}`;
  });

export default async function keyboardAndViews(ctx) {
  const ws = tempDir('keys', ctx);
  for (const f of ['palletizing.xml', 'stamping.xml']) copyFileSync(path.join(REPO_DIR, 'examples', f), path.join(ws, f));
  const { studio, page, errors } = await session(ctx, ws, { file: 'palletizing.xml', view: 'editor' });
  await page.waitForSelector(byTestId('op-node'));
  await waitValid(page, true);

  // Tab from the toolbar visits the boxes in the model's order, then the edges in the file's
  // order (React Flow's document has the edges first), then the zoom buttons, and never stops
  // on React Flow's attribution, which stays in view.
  const xml = readFileSync(path.join(ws, 'palletizing.xml'), 'utf8');
  const ops = [...xml.matchAll(/<operation id="([^"]+)"/g)].map((m) => `node:${m[1]}`);
  const arrows = [...xml.matchAll(/<edge from="([^"]+)" to="([^"]+)"/g)].map((m) => `edge:edge:${m[1]}->${m[2]}`);
  await page.focus(byTestId('toggle-conditions'));
  const stops = [];
  for (let i = 0; i < 40 && (await page.evaluate(() => !!document.activeElement?.closest('[data-testid="graph"]'))); i++) {
    await page.keyboard.press('Tab');
    stops.push(await focused(page));
  }
  const want = [...ops, ...arrows, 'BUTTON:Zoom In'];
  assert(
    want.every((w, i) => stops[i] === w),
    `Tab went through the boxes, then the edges:\n  wanted ${want.join(' ')}\n  got    ${stops.join(' ')}`,
  );
  assert(!stops.includes('attribution'), `Tab never stops on the attribution: ${stops.join(' ')}`);
  assert(await page.isVisible('.react-flow__attribution a'), 'the attribution is still shown');
  // Shift+Tab from the first edge goes back to the last box.
  await page.locator(`.react-flow__edge[data-id="${arrows[0].slice('edge:'.length)}"]`).focus();
  await page.keyboard.press('Shift+Tab');
  assert((await focused(page)) === ops.at(-1), `Shift+Tab from the first edge: ${await focused(page)}`);
  // After a click on the graph's background, Tab goes to the first box.
  const bg = await page.locator('.react-flow__pane').boundingBox();
  await page.mouse.click(bg.x + bg.width - 30, bg.y + bg.height - 30);
  await page.keyboard.press('Tab');
  assert((await focused(page)) === ops[0], `Tab after a click on the background: ${await focused(page)}`);

  // Tab to an operation's box and press Enter: its form opens, as on a click.
  await page.locator('.react-flow__node[data-id="bottle-2"]').focus();
  await page.keyboard.press('Enter');
  await page.waitForSelector(`${byTestId('op-form')}[data-op="bottle-2"]`);

  // A drop-down changed with the keyboard keeps the focus; Ctrl+Z there undoes the change.
  const to = byTestId('param-to');
  const before = await page.$eval(to, (e) => e.value);
  const other = await page.$eval(to, (e, b) => [...e.options].map((o) => o.value).find((v) => v && v !== b), before);
  await page.selectOption(to, other);
  await page.waitForSelector(byTestId('unsaved-marker'));
  await page.focus(to);
  await page.keyboard.press('Control+z');
  await page.waitForSelector(byTestId('unsaved-marker'), { state: 'detached' });
  assert((await page.$eval(to, (e) => e.value)) === before, 'Ctrl+Z from the drop-down undid its change');

  // Renaming the operation: its box stays where it was, its form stays open, and the
  // edge to its lid follows (checked in the saved file below).
  // Where the box stands in the graph (the view may still be fitting itself to the layout).
  const placed = (id) => page.$eval(`.react-flow__node[data-id="${id}"]`, (e) => e.style.transform).catch(() => null);
  // elk's layout lands some time after the quick one: read the place once it stands still
  // (read before, the rename seemed to move the box by elk's shift of every box).
  await page.waitForSelector(`${byTestId('auto-layout')}:not([disabled])`);
  let was = await placed('bottle-2');
  for (let settled = 0; settled < 3; ) {
    await page.waitForTimeout(150);
    const again = await placed('bottle-2');
    settled = again === was ? settled + 1 : 0;
    was = again;
  }
  await page.fill(byTestId('element-id'), 'second-bottle');
  await page.keyboard.press('Enter');
  await page.waitForSelector(`${byTestId('op-form')}[data-op="second-bottle"]`);
  const now = await placed('second-bottle');
  assert(was !== null && now === was, `the renamed box stayed where it was: ${was}, then ${now}`);
  assert((await placed('bottle-2')) === null, 'no box is left under the old id');

  // Ctrl+S while typing in a field saves the file with what was typed.
  const pane = await page.locator('.react-flow__pane').boundingBox();
  await page.mouse.click(pane.x + pane.width - 30, pane.y + pane.height - 30);
  await page.waitForSelector(byTestId('task-form'));
  await page.fill(byTestId('task-name'), 'palletizing-saved-by-keys');
  await page.keyboard.press('Control+s');
  await page.waitForFunction(() => /Saved palletizing\.xml/.test(document.querySelector('[data-testid="notice"]')?.textContent ?? ''));
  const onDisk = readFileSync(path.join(ws, 'palletizing.xml'), 'utf8');
  assert(onDisk.includes('name="palletizing-saved-by-keys"'), 'Ctrl+S from the field saved the typed name');
  assert(
    onDisk.includes('<operation id="second-bottle"') && onDisk.includes('<edge from="second-bottle" to="lid-2"/>'),
    'the rename reached the operation and its edge',
  );

  // Opening another file and going Back: the address still names the file shown.
  await page.click(byTestId('tab-files'));
  await page.click(`${byTestId('file-item')}[data-path="stamping.xml"] ${byTestId('file-open')}`);
  await page.waitForFunction(() => document.querySelector('[data-testid="file-name"]')?.textContent === 'stamping.xml');
  const named = () => page.evaluate(() => new URL(window.location.href).searchParams.get('file'));
  // Opening from the Files view switches to the editor: the address follows at once.
  await page.waitForFunction(() => window.location.hash === '#/editor');
  assert((await named()) === 'stamping.xml', `the address names the opened file: ${await named()}`);
  await page.click(byTestId('tab-editor'));
  await page.goBack();
  await page.goBack();
  await page.waitForFunction(() => new URL(window.location.href).searchParams.get('file') === 'stamping.xml');
  assert((await page.textContent(byTestId('file-name'))) === 'stamping.xml', 'the shown file is the one named');

  // Adding positions one click after another: the table does not move under the pointer.
  await page.click(byTestId('tab-workcell'));
  await page.click(byTestId('mode-add-position'));
  const svg = byTestId('cell-svg');
  const viewBox = () => page.$eval(svg, (e) => e.getAttribute('viewBox'));
  const framed = await viewBox();
  const box = await page.locator(svg).boundingBox();
  const count = () => page.$$eval(`${svg} ${byTestId('cell-position')}`, (els) => els.length);
  const positions = await count();
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.25);
  await page.waitForFunction(
    ([sel, n]) => document.querySelectorAll(`${sel} [data-testid="cell-position"]`).length === n + 1,
    [svg, positions],
  );
  assert((await viewBox()) === framed, `the view held still: ${framed} then ${await viewBox()}`);

  // A replay of the model as it was says so once the model changed.
  await page.click(byTestId('tab-simulation'));
  await waitValid(page, true);
  await page.click(byTestId('sim-run'));
  await page.waitForSelector(byTestId('player'));
  assert((await page.$(byTestId('sim-stale'))) === null, 'a fresh run is not marked stale');
  await page.click(byTestId('undo'));
  await page.waitForSelector(byTestId('sim-stale'));
  await screenshot(page, 'keyboard-and-views-stale');

  // A problem about an edge makes that edge the graph's selection: ✕ Delete then removes
  // the edge, not the box clicked before (which deleted a whole operation).
  await page.click(byTestId('tab-editor'));
  await page.click('.react-flow__node[data-id="load-1"]');
  await page.selectOption(byTestId('add-pred'), 'unload-1');
  await page.waitForSelector(`${byTestId('diagnostic')}[data-code="E201"]`);
  await page.click('.react-flow__node[data-id="stamp-2"]');
  await page.click(`${byTestId('diagnostic')}[data-code="E201"] button`);
  await page.waitForSelector('.react-flow__edge.selected[data-id="edge:unload-1->load-1"]', { state: 'attached' });
  await page.click(byTestId('delete-selection'));
  await page.waitForSelector(`${byTestId('diagnostic')}[data-code="E201"]`, { state: 'detached' });
  assert((await page.$('.react-flow__node[data-id="stamp-2"]')) !== null, 'the box clicked before is still there');

  // Delete from the keyboard keeps the focus in the graph, so Tab goes on with its first box
  // (it fell to the page's body, 18 Tabs from the graph).
  await page.locator('.react-flow__node[data-id="stamp-2"]').focus();
  await page.keyboard.press('Enter');
  await page.waitForSelector(`${byTestId('op-form')}[data-op="stamp-2"]`);
  await page.keyboard.press('Delete');
  await page.waitForSelector('.react-flow__node[data-id="stamp-2"]', { state: 'detached' });
  await page.keyboard.press('Tab');
  const afterDelete = await focused(page);
  assert(afterDelete.startsWith('node:'), `Tab after Delete goes to a box: ${afterDelete}`);
  await page.click(byTestId('undo'));
  await page.waitForSelector('.react-flow__node[data-id="stamp-2"]');

  // Saving a model with errors asks first, without a refused request in the console
  // (checked by assertNoPageErrors below); cancelling leaves the file as it was.
  await page.click('.react-flow__node[data-id="load-1"]');
  await page.selectOption(byTestId('param-to'), '');
  await waitValid(page, false);
  const kept = readFileSync(path.join(ws, 'stamping.xml'), 'utf8');
  await page.keyboard.press('Control+s');
  await page.waitForSelector(byTestId('dialog'));
  assert(/Save a model with errors\?/.test(await page.textContent(byTestId('dialog'))), 'the save asks first');
  await page.click(byTestId('dialog-cancel'));
  assert(readFileSync(path.join(ws, 'stamping.xml'), 'utf8') === kept, 'a cancelled save writes nothing');

  // Opening another file with changes not saved offers to save them first, when the model
  // can be saved without a second question.
  await page.click(byTestId('undo'));
  await waitValid(page, true);
  await page.click('.react-flow__pane');
  await page.fill(byTestId('task-name'), 'stamping-kept');
  await page.keyboard.press('Enter');
  await page.waitForSelector(byTestId('unsaved-marker'));
  await page.click(byTestId('tab-files'));
  await page.click(`${byTestId('file-item')}[data-path="palletizing.xml"] ${byTestId('file-open')}`);
  await page.click(byTestId('dialog-alternative'));
  await page.waitForSelector(`${byTestId('op-node')}[data-op="lid-1"]`);
  assert(readFileSync(path.join(ws, 'stamping.xml'), 'utf8').includes('name="stamping-kept"'), 'Save, then go on saved the changes first');

  // Fit on a chain of 40 operations at 1280×720 keeps the boxes readable (fitted whole it
  // was zoom 0.056) and shows the chain's start; the rest is a pan away.
  const in2 = path.join(ws, 'chain.IN2');
  const chain = Array.from({ length: 39 }, (_, i) => `${i + 1},${i + 2}`);
  writeFileSync(in2, ['40', ...Array(40).fill('5'), ...chain, '-1,-1', ''].join('\n'));
  const imported = flexteam(['import', 'salbp', in2, '-o', path.join(ws, 'chain.xml')]);
  assert(imported.status === 0, `the chain was imported: ${imported.stderr}`);
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(pageUrl(studio.url, { file: 'chain.xml', view: 'editor' }));
  await page.waitForSelector(`${byTestId('auto-layout')}:not([disabled])`);
  await page.click(byTestId('fit-view'));
  const zoom = () =>
    page.$eval('.react-flow__viewport', (e) => Number(/scale\(([^)]+)\)/.exec(e.style.transform)?.[1] ?? NaN));
  await page.waitForFunction(() => /scale\(0\.7\)/.test(document.querySelector('.react-flow__viewport')?.style.transform ?? ''));
  assert((await zoom()) >= 0.7, `Fit kept a readable zoom: ${await zoom()}`);
  const inView = (id) =>
    page.$eval(`.react-flow__node[data-id="${id}"]`, (n) => {
      const c = document.querySelector('.graph-canvas').getBoundingClientRect();
      const b = n.getBoundingClientRect();
      return b.left >= c.left && b.right <= c.right && b.top >= c.top && b.bottom <= c.bottom;
    });
  assert((await inView('task-1')) && !(await inView('task-40')), 'Fit shows the start of the chain, not its end');
  await screenshot(page, 'keyboard-and-views-chain-fit');
  assertNoPageErrors(errors);
}

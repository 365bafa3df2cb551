//! E2E 11: the graph of a file just opened is fitted to the window it is shown in, narrow or
//! wide (narrow, into the part of the scrolling page in sight), also when the window changes
//! size after the file was opened (snapped to half the screen, a tablet turned) or while
//! another tab was shown; a view the user moved is kept.
import { copyFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir, viewStill } from '../lib.mjs';

const transform = (page) => page.$eval('.react-flow__viewport', (e) => e.style.transform);

/** The operations' boxes that lie wholly outside the graph's area, and how many there are. */
const outOfView = (page) =>
  page.evaluate(() => {
    const c = document.querySelector('.graph-canvas').getBoundingClientRect();
    const boxes = [...document.querySelectorAll('.react-flow__node-op')].map((n) => n.getBoundingClientRect());
    const out = boxes.filter((b) => b.right <= c.left || b.left >= c.right || b.bottom <= c.top || b.top >= c.bottom);
    return { out: out.length, of: boxes.length };
  });

/** The operations' boxes not wholly in sight: outside the graph's area or below the window's edge. */
const outOfSight = (page) =>
  page.evaluate(() => {
    const c = document.querySelector('.graph-canvas').getBoundingClientRect();
    const bottom = Math.min(c.bottom, window.innerHeight);
    return [...document.querySelectorAll('.react-flow__node-op')]
      .filter((n) => {
        const b = n.getBoundingClientRect();
        return b.left < c.left || b.right > c.right || b.top < c.top || b.bottom > bottom;
      })
      .map((n) => n.dataset.id);
  });

/** Waits for elk's layout and the fits that follow it. */
async function laidOut(page) {
  await page.waitForSelector(byTestId('op-node'));
  await page.waitForSelector(`${byTestId('auto-layout')}:not([disabled])`);
  await viewStill(page);
}

/** Fails unless the view is the one ⤢ Fit gives (which it then is, either way). */
async function assertFitted(page, what) {
  const shown = await transform(page);
  const { out, of } = await outOfView(page);
  await page.click(byTestId('fit-view'));
  await viewStill(page);
  const fitted = await transform(page);
  assert(
    shown === fitted,
    `${what}: the graph is shown as ⤢ Fit shows it (${out} of ${of} boxes were out of view)\n  shown  ${shown}\n  Fit    ${fitted}`,
  );
}

export default async function windowFit(ctx) {
  const ws = tempDir('window-fit', ctx);
  for (const f of ['assembly.xml', 'stamping.xml']) copyFileSync(path.join(REPO_DIR, 'examples', f), path.join(ws, f));

  // Opened in a narrow window (the panels stacked), and in a wide one.
  {
    const { page, errors } = await session(ctx, ws, { file: 'stamping.xml', view: 'editor', width: 800, height: 600 });
    await laidOut(page);
    await assertFitted(page, 'stamping.xml opened at 800x600');
    // There the page scrolls, and the graph's area runs on below the window's edge: the
    // graph was fitted to all of that area, its lower row cut off by the window.
    await page.click(byTestId('tab-files'));
    await page.click(`${byTestId('file-item')}[data-path="assembly.xml"] ${byTestId('file-open')}`);
    await page.waitForSelector('.react-flow__node[data-id="cap-1"]');
    await laidOut(page);
    await screenshot(page, 'window-fit-800x600');
    const hidden = await outOfSight(page);
    assert(hidden.length === 0, `assembly.xml opened at 800x600: every box in sight without scrolling, but not ${hidden.join(', ')}`);
    await assertFitted(page, 'assembly.xml opened at 800x600');
    assertNoPageErrors(errors);
  }
  const { page, errors } = await session(ctx, ws, { file: 'assembly.xml', view: 'editor', width: 1400, height: 900 });
  await laidOut(page);
  assert((await outOfView(page)).out === 0, 'assembly.xml at 1400x900: every box in view');
  await assertFitted(page, 'assembly.xml opened at 1400x900');

  // The window narrowed after the file was opened: the view was left as fitted for the wide
  // one, the whole graph below the narrow window's graph area.
  await page.setViewportSize({ width: 800, height: 600 });
  await viewStill(page);
  await screenshot(page, 'window-fit-narrowed');
  await assertFitted(page, 'assembly.xml opened at 1400x900, the window then narrowed to 800x600');
  // And widened again.
  await page.setViewportSize({ width: 1400, height: 900 });
  await viewStill(page);
  await assertFitted(page, 'the window widened back to 1400x900');

  // Resized while another tab is shown: coming back, the graph is fitted to the new size.
  await page.click(byTestId('tab-workcell'));
  await page.waitForSelector(byTestId('editor'), { state: 'detached' });
  await page.setViewportSize({ width: 800, height: 600 });
  await page.click(byTestId('tab-editor'));
  await page.waitForSelector(byTestId('op-node'));
  await viewStill(page);
  await assertFitted(page, 'the window narrowed while the Workcell tab was shown');

  // A view the user zoomed stays as it is when the window changes size.
  const canvas = await page.locator('.graph-canvas').boundingBox();
  await page.mouse.move(canvas.x + canvas.width / 2, canvas.y + 40);
  await page.mouse.wheel(0, 200);
  await viewStill(page);
  const zoomed = await transform(page);
  await page.setViewportSize({ width: 900, height: 700 });
  await viewStill(page);
  assert((await transform(page)) === zoomed, `a view the user zoomed is kept through a resize: ${zoomed} became ${await transform(page)}`);
  assertNoPageErrors(errors);
}

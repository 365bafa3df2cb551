//! E2E 12: the notice (here a refusal, which stays until closed) covers neither the tabs nor
//! the header's buttons, and moves nothing on the page, at the sizes of a desktop, a tablet
//! lying and standing, and a small window.
import { copyFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir } from '../lib.mjs';

const SIZES = [
  [1400, 900],
  [1024, 768],
  [800, 600],
  [768, 1024],
  [600, 800],
];

/** The boxes of what must stay reachable, and where the view begins. */
const frame = (page) =>
  page.evaluate(() => {
    const box = (e) => {
      const r = e.getBoundingClientRect();
      return { x: r.left, y: r.top, right: r.right, bottom: r.bottom };
    };
    const controls = [...document.querySelectorAll('header [role="tab"], header button')].map((e) => ({ name: e.textContent.trim(), ...box(e) }));
    return { controls, main: document.querySelector('.main').getBoundingClientRect().top };
  });

const meets = (a, b) => a.x < b.right && b.x < a.right && a.y < b.bottom && b.y < a.bottom;

export default async function noticePlace(ctx) {
  const ws = tempDir('notice', ctx);
  copyFileSync(path.join(REPO_DIR, 'examples/palletizing.xml'), path.join(ws, 'palletizing.xml'));
  const { page, errors } = await session(ctx, ws, { file: 'palletizing.xml', view: 'editor' });
  await page.waitForSelector(byTestId('op-node'));
  await page.click('.react-flow__node[data-id="bottle-1"]');
  await page.waitForSelector(`${byTestId('op-form')}[data-op="bottle-1"]`);
  for (const [width, height] of SIZES) {
    await page.setViewportSize({ width, height });
    await page.waitForTimeout(100);
    const before = await frame(page);
    // An id another operation has: refused, with a red notice that stays.
    await page.fill(byTestId('element-id'), 'lid-1');
    await page.keyboard.press('Enter');
    await page.waitForSelector(`${byTestId('notice')}.error`);
    const notice = await page.$eval(byTestId('notice'), (e) => {
      const r = e.getBoundingClientRect();
      return { x: r.left, y: r.top, right: r.right, bottom: r.bottom };
    });
    const shot = await screenshot(page, `notice-place-${width}x${height}`);
    const after = await frame(page);
    assert(after.main === before.main, `${width}x${height}: the notice moved the page: the view began at ${before.main}, then at ${after.main}`);
    const covered = before.controls.filter((c) => meets(c, notice)).map((c) => c.name);
    assert(covered.length === 0, `${width}x${height}: the notice covers ${covered.join(', ')} (see ${shot})`);
    assert(notice.x >= 0 && notice.right <= width && notice.bottom <= height, `${width}x${height}: the notice is in the window: ${JSON.stringify(notice)}`);
    await page.click(`${byTestId('notice')} button`);
    await page.waitForSelector(byTestId('notice'), { state: 'detached' });
    await page.keyboard.press('Escape');
  }
  // Each refusal is the server's 400, which the browser logs as a failed request.
  assertNoPageErrors(errors.filter((e) => !/status of 400 \(Bad Request\)/.test(e)));
}

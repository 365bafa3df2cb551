//! E2E 10: two operations with one id (E101) are both drawn, each with its own problems,
//! and renaming the first (from the second's form) mends it. Drawn once, the second could
//! not be seen or selected, and its problems showed on the first.
import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { assert, assertNoPageErrors, byTestId, REPO_DIR, screenshot, session, tempDir } from '../lib.mjs';

export default async function duplicateIds(ctx) {
  const ws = tempDir('dup', ctx);
  const file = path.join(ws, 'stamping.xml');
  copyFileSync(path.join(REPO_DIR, 'examples', 'stamping.xml'), file);
  const xml = readFileSync(file, 'utf8');
  const first = /<operation id="stamp-1"[^>]*\/>/.exec(xml);
  assert(first, 'the example has stamp-1');
  // A second stamp-1 right after the first, at a position that does not exist.
  const copy = first[0].replace(/at="[^"]*"/, 'at="nowhere"');
  writeFileSync(file, xml.replace(first[0], `${first[0]}\n    ${copy}`));
  const { page, errors } = await session(ctx, ws, { file: 'stamping.xml', view: 'editor' });
  await page.waitForSelector(byTestId('op-copy'));

  const boxes = await page.$$eval(`${byTestId('op-node')}[data-op="stamp-1"]`, (ns) =>
    ns.map((n) => ({
      copy: n.querySelector('[data-testid="op-copy"]')?.textContent ?? null,
      text: n.textContent,
      problems: n.querySelector('[data-testid="op-problems"]')?.getAttribute('title') ?? '',
    })),
  );
  assert(boxes.length === 2, `both stamp-1 are drawn: ${JSON.stringify(boxes)}`);
  const [one, two] = boxes;
  assert(one.copy === null && two.copy === 'copy 2', `the second is marked: ${JSON.stringify(boxes)}`);
  assert(two.text.includes('nowhere') && /E105/.test(two.problems), `the second shows its own position and problem: ${JSON.stringify(two)}`);
  assert(!/E105/.test(one.problems + one.text), `the first does not show the second's problem: ${JSON.stringify(one)}`);

  await page.click(byTestId('op-copy'));
  await page.waitForSelector(byTestId('op-copy-form'));
  await screenshot(page, 'duplicate-ids-copy');
  await page.click(byTestId('select-first-copy'));
  await page.waitForSelector(`${byTestId('op-form')}[data-op="stamp-1"]`);
  await page.fill(byTestId('element-id'), 'stamp-1-first');
  await page.keyboard.press('Enter');
  await page.waitForSelector(byTestId('op-copy'), { state: 'detached' });
  const ids = await page.$$eval(byTestId('op-node'), (ns) => ns.map((n) => n.dataset.op));
  assert(ids.includes('stamp-1-first') && ids.filter((i) => i === 'stamp-1').length === 1, `renamed apart: ${ids.join(' ')}`);
  assertNoPageErrors(errors);
}

//! The e2e tests' harness: the real studio server on a temporary workspace, Debian's
//! chromium through playwright-core, screenshots, and small DOM helpers.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const WEB_DIR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const REPO_DIR = path.resolve(WEB_DIR, '..');
export const BIN = path.resolve(WEB_DIR, process.env.FLEXTEAM_BIN ?? '../target/debug/flexteam');
export const SHOTS = path.resolve(REPO_DIR, 'target/e2e-screenshots');
/**
 * A built web app (`vite build --outDir DIR`) to serve instead of the one the binary embeds:
 * the web app's changes tried against a binary built before them, without building it again.
 */
export const WEB_DIST = process.env.FLEXTEAM_WEB_DIST ? path.resolve(WEB_DIR, process.env.FLEXTEAM_WEB_DIST) : null;
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

export class Failure extends Error {}

export function assert(cond, message) {
  if (!cond) throw new Failure(message);
}

/** A fresh temporary folder, removed after the test (`ctx` null: the caller removes it). */
export function tempDir(prefix, ctx = null) {
  const dir = mkdtempSync(path.join(tmpdir(), `flexteam-e2e-${prefix}-`));
  if (ctx) ctx.cleanups.push(() => rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/** Runs the flexteam binary to completion (killed after `timeoutMs`, if given): { status, stdout, stderr }. */
export function flexteam(args, timeoutMs = undefined) {
  const r = spawnSync(BIN, args, { encoding: 'utf8', timeout: timeoutMs, killSignal: 'SIGKILL' });
  if (r.error) throw new Failure(`cannot run ${BIN} ${args[0] ?? ''}: ${r.error.message}`);
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

/**
 * `flexteam studio WORKSPACE --bind 127.0.0.1:0`, resolved with the URL it prints once it
 * listens. The server is killed by `stop()` (and when this process exits).
 */
export function startStudio(workspace, extra = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(BIN, ['studio', workspace, '--bind', '127.0.0.1:0', ...extra], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let out = '';
    let err = '';
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');
      reject(new Failure(`the studio printed no URL within 30 s\nstdout: ${out}\nstderr: ${err}`));
    }, 30_000);
    const stop = () =>
      new Promise((done) => {
        if (proc.exitCode !== null || proc.signalCode !== null) return done();
        proc.once('exit', () => done());
        proc.kill('SIGTERM');
        setTimeout(() => proc.kill('SIGKILL'), 3000).unref();
      });
    // One listener per studio still running, removed once it exits: one per studio ever
    // started passed Node's limit of ten (a warning) as the tests grew.
    const killAtExit = () => proc.kill('SIGKILL');
    process.once('exit', killAtExit);
    proc.once('exit', () => process.off('exit', killAtExit));
    proc.stdout.setEncoding('utf8');
    proc.stderr.setEncoding('utf8');
    proc.stdout.on('data', (chunk) => {
      out += chunk;
      const m = /(https?:\/\/127\.0\.0\.1:\d+\/\S*)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[1], stop, output: () => out + err });
      }
    });
    proc.stderr.on('data', (chunk) => {
      err += chunk;
    });
    proc.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Failure(`the studio exited (${code}) before printing its URL\nstdout: ${out}\nstderr: ${err}`));
    });
  });
}

/** The studio's URL with the page's query (`file`) and view (`#/editor`) set. */
export function pageUrl(base, { file, view } = {}) {
  const u = new URL(base);
  if (file) u.searchParams.set('file', file);
  if (view) u.hash = `#/${view}`;
  return u.toString();
}

/** A fresh chromium profile and page. */
export async function openBrowser({ width = 1400, height = 900 } = {}) {
  const profile = tempDir('profile');
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width, height },
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  const close = async () => {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { context, page, errors, close };
}

export async function screenshot(page, name) {
  mkdirSync(SHOTS, { recursive: true });
  const file = path.join(SHOTS, `${name}.png`);
  await page.screenshot({ path: file, fullPage: false });
  return file;
}

export const byTestId = (id) => `[data-testid="${id}"]`;

/** Client coordinates of a table point (metres) in a workcell SVG. */
export async function tableToClient(page, svgSelector, x, y) {
  return page.$eval(
    svgSelector,
    (svg, p) => {
      const ctm = svg.getScreenCTM();
      const pt = new DOMPoint(-p.y * 1000, -p.x * 1000).matrixTransform(ctm);
      return { x: pt.x, y: pt.y };
    },
    { x, y },
  );
}

/** The centre of an element's box. */
export async function centre(page, selector) {
  const box = await page.locator(selector).first().boundingBox();
  assert(box, `${selector} is not visible`);
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

/**
 * Waits until every element of `selectors` is on the page and stands still for a few
 * animation frames. A click on "Fit" only queues the fit (React Flow applies it in a
 * later render), so a handle measured at once may be where it stood before: a drag
 * from there starts on the empty pane and pans the view instead of connecting.
 */
export async function settled(page, selectors, frames = 3) {
  await page.waitForFunction(
    ([sels, want]) => {
      const boxes = sels.map((s) => document.querySelector(s)?.getBoundingClientRect());
      if (boxes.some((b) => !b || b.width === 0)) return false;
      const key = boxes.map((b) => `${b.x},${b.y},${b.width},${b.height}`).join(';');
      const w = window;
      if (w.__settledKey === key) w.__settledFrames += 1;
      else {
        w.__settledKey = key;
        w.__settledFrames = 0;
      }
      return w.__settledFrames >= want;
    },
    [selectors, frames],
    { polling: 'raf', timeout: 10_000 },
  );
}

/** A mouse drag in small steps, so pointer-move handlers see the way. */
/** Waits until the graph's view stands still (React Flow fits it once elk's layout lands). */
export async function viewStill(page) {
  const viewport = () => page.$eval('.react-flow__viewport', (e) => e.style.transform);
  for (let still = 0, was = await viewport(); still < 4; ) {
    await page.waitForTimeout(150);
    const now = await viewport();
    still = now === was ? still + 1 : 0;
    was = now;
  }
}

export async function drag(page, from, to, steps = 12) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(from.x + ((to.x - from.x) * i) / steps, from.y + ((to.y - from.y) * i) / steps);
  }
  await page.mouse.up();
}

/** Waits until the model is valid (or invalid) as the header says. */
export async function waitValid(page, valid = true, timeout = 15_000) {
  await page.waitForSelector(`${byTestId('validity')}[data-valid="${valid}"]`, { timeout });
}

/** The studio's JSON API, from the test itself (the token, if any, is in the base URL). */
export async function apiGet(base, apiPath) {
  const u = new URL(base);
  const token = u.searchParams.get('token');
  const url = new URL(apiPath, u.origin);
  if (token) url.searchParams.set('token', token);
  const r = await fetch(url, { headers: token ? { Authorization: `Bearer ${token}` } : {} });
  if (!r.ok) throw new Failure(`GET ${apiPath}: ${r.status} ${await r.text()}`);
  return r.json();
}

const MIME = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.svg': 'image/svg+xml', '.png': 'image/png', '.json': 'application/json', '.woff2': 'font/woff2' };

/** Serves the studio's pages from `WEB_DIST`, its API from the server itself (SPA fallback to index.html, as the server has). */
async function serveWebDist(context, base) {
  const origin = new URL(base).origin;
  await context.route(
    (url) => url.origin === origin && !url.pathname.startsWith('/api'),
    (route) => {
      const rel = decodeURIComponent(new URL(route.request().url()).pathname).replace(/^\/+/, '');
      let file = path.join(WEB_DIST, rel);
      if (!file.startsWith(WEB_DIST) || !existsSync(file) || !statSync(file).isFile()) file = path.join(WEB_DIST, 'index.html');
      return route.fulfill({ status: 200, body: readFileSync(file), contentType: MIME[path.extname(file)] ?? 'application/octet-stream' });
    },
  );
}

/** A studio on `workspace` (with more `args`) and a browser on its page, both cleaned up after the test. */
export async function session(ctx, workspace, { file, view, width, height, init, args = [] } = {}) {
  const studio = await startStudio(workspace, args);
  ctx.cleanups.push(studio.stop);
  const browser = await openBrowser({ width, height });
  ctx.cleanups.push(browser.close);
  ctx.page = browser.page;
  if (WEB_DIST) await serveWebDist(browser.context, studio.url);
  if (init) await browser.page.addInitScript(init);
  await browser.page.goto(pageUrl(studio.url, { file, view }));
  return { studio, page: browser.page, errors: browser.errors };
}

/** Fails on uncaught errors the page logged (React errors, failed requests shown as errors). */
export function assertNoPageErrors(errors) {
  const real = errors.filter((e) => !/favicon/.test(e));
  assert(real.length === 0, `the page logged errors:\n${real.join('\n')}`);
}

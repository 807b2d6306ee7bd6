// End-to-end test of the web client (web/) in Debian's chromium, driven by
// playwright-core, against the real photonfarm-server and a real worker (llvmpipe
// without a GPU). Registered with CTest as Browser.EndToEnd (tests/CMakeLists.txt).
//
//   PHOTONFARM_SERVER=build/server/photonfarm-server PHOTONFARM_BIN=build/worker/photonfarm \
//     node tests/browser/e2e.mjs
//
// Exit 77 (CTest: skipped) only when tests/browser/node_modules is missing
// (`npm ci --prefix tests/browser` installs it); anything else that goes wrong fails.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..');
if (!existsSync(join(here, 'node_modules', 'playwright-core'))) {
  console.log('SKIP: tests/browser/node_modules is missing (run: npm ci --prefix tests/browser)');
  process.exit(77);
}
const { chromium } = await import('playwright-core');

const SERVER = process.env.PHOTONFARM_SERVER || join(repo, 'build/server/photonfarm-server');
const BIN = process.env.PHOTONFARM_BIN || join(repo, 'build/worker/photonfarm');
const ARTIFACTS = process.env.PHOTONFARM_ARTIFACTS || join(repo, 'build', 'browser-artifacts');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const CLIENT = 'e2e-client-token';
const WORKER = 'e2e-worker-token';
const started = Date.now();

const tmp = mkdtempSync(join(tmpdir(), 'photonfarm-e2e-'));
const children = [];
const logs = {};
let browser = null;
let failed = false;

function log(msg) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1)}s] ${msg}`);
}

function check(cond, msg) {
  if (!cond) throw new Error(`check failed: ${msg}`);
  log(`ok: ${msg}`);
}

function start(name, cmd, args) {
  const child = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env } });
  logs[name] = '';
  const keep = (d) => (logs[name] = (logs[name] + d).slice(-20000));
  child.stdout.on('data', keep);
  child.stderr.on('data', keep);
  child.on('exit', (code, sig) => keep(`\n[${name} exited: ${code ?? sig}]\n`));
  children.push(child);
  return child;
}

async function waitFor(what, fn, timeoutMs = 30000, everyMs = 100) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, everyMs));
  }
}

async function apiGet(url, path, as = 'json') {
  const res = await fetch(url + path, { headers: { Authorization: `Bearer ${CLIENT}` } });
  if (!res.ok) throw new Error(`GET ${path}: HTTP ${res.status} ${await res.text()}`);
  return as === 'json' ? res.json() : Buffer.from(await res.arrayBuffer());
}

async function main() {
  mkdirSync(ARTIFACTS, { recursive: true });
  check(existsSync(CHROMIUM), `chromium at ${CHROMIUM} (scripts/install-deps installs it)`);

  // The server on a free port, with tokens (so the page's bearer token path is tested).
  const portFile = join(tmp, 'port');
  start('server', SERVER, [
    '--data', join(tmp, 'data'), '--port', '0', '--port-file', portFile, '--web', join(repo, 'web'),
    '--client-token', CLIENT, '--worker-token', WORKER, '--preview-interval-ms', '0',
  ]);
  const port = await waitFor('the server port file', () => existsSync(portFile) && readFileSync(portFile, 'utf8').trim());
  const url = `http://127.0.0.1:${port}`;
  await waitFor('/healthz', () => fetch(`${url}/healthz`).then((r) => r.ok, () => false));
  log(`server at ${url}`);

  // Static files stay inside web/.
  for (const p of ['/../CMakeLists.txt', '/%2e%2e/CMakeLists.txt', '/..%2fCMakeLists.txt']) {
    const r = await fetch(url + p);
    const body = await r.text();
    check(!body.includes('cmake_minimum_required'), `${p} does not reach outside web/ (HTTP ${r.status})`);
  }

  start('worker', BIN, [
    'worker', '--server', url, '--token', WORKER, '--name', 'e2e-worker', '--cache-dir', join(tmp, 'cache'),
    '--preview-every', '0', '--poll-seconds', '2',
  ]);

  browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run'],
  });
  const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 1000 } });
  const page = await context.newPage();
  const consoleErrors = [];
  page.on('console', (m) => m.type() === 'error' && consoleErrors.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));

  const t0 = Date.now();
  await page.goto(url + '/');
  await page.waitForSelector('#set-width');
  log(`page and settings form ready in ${Date.now() - t0} ms`);

  // The token, kept in localStorage.
  await page.fill('#token', CLIENT);
  await page.click('#token-form button[type=submit]');
  check((await page.evaluate(() => localStorage.getItem('photonfarm.clientToken'))) === CLIENT, 'token saved');

  // Upload through the file input; the page shows what the server found.
  await page.setInputFiles('#scene-file', join(repo, 'scenes', 'cornell_box.glb'));
  await page.waitForSelector('#scene-summary dd[data-field=triangles]');
  const triangles = Number(await page.textContent('#scene-summary dd[data-field=triangles]'));
  const lights = Number(await page.textContent('#scene-summary dd[data-field=lights]'));
  check(triangles > 0 && lights > 0, `scene summary: ${triangles} triangles, ${lights} light(s)`);

  // Validation messages come from the schema's minimum/maximum.
  await page.fill('#set-width', '0');
  check((await page.textContent('#set-width-error')).includes('at least 1'), 'width 0 → "at least 1" message');
  await page.fill('#set-width', '99999');
  check((await page.textContent('#set-width-error')).includes('at most 16384'), 'width 99999 → "at most 16384"');

  // Record every frame the canvas draws: its pixels, not the DOM.
  await page.evaluate(() => {
    window.__frames = [];
    const canvas = document.getElementById('view-canvas');
    new MutationObserver(() => {
      if (canvas.dataset.frames === '0') return;  // a new job's cleared canvas
      const { width, height } = canvas;
      const d = canvas.getContext('2d').getImageData(0, 0, width, height).data;
      let sum = 0;
      let lit = 0;
      let hash = 2166136261;
      for (let i = 0; i < d.length; i += 4) {
        const v = d[i] + d[i + 1] + d[i + 2];
        sum += v;
        if (v > 24) lit += 1;
        hash = Math.imul(hash ^ (d[i] | (d[i + 1] << 8) | (d[i + 2] << 16)), 16777619);
      }
      window.__frames.push({ width, height, mean: sum / (3 * width * height), lit: lit / (width * height),
        hash: hash >>> 0, passes: Number(canvas.dataset.passes) });
    }).observe(canvas, { attributes: true, attributeFilter: ['data-frames'] });
  });

  // Job 1: the tiny render, watched to the end.
  await page.fill('#job-name', 'e2e tiny');
  for (const [k, v] of Object.entries({ width: 64, height: 48, passes: 4, photons: 5000 })) await page.fill(`#set-${k}`, String(v));
  await page.click('#render');
  const job1 = await waitFor('the watch view', () => page.getAttribute('#watch', 'data-job'));
  log(`job 1: ${job1}`);
  await page.waitForSelector(`#job-rows tr[data-id="${job1}"][data-state=done]`, { timeout: 60000 });
  await waitFor('the connection to close', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'closed');
  const frames = await page.evaluate(() => window.__frames);
  log(`frames drawn: ${JSON.stringify(frames)}`);
  check(frames.length >= 2, `at least two preview updates drawn on the canvas (${frames.length})`);
  check(frames.every((f) => f.width === 64 && f.height === 48), 'canvas at the image\'s real size, 64×48');
  check(frames.every((f) => f.mean > 5 && f.lit > 0.2), 'every drawn frame is non-black');
  check(frames.some((f, i) => i > 0 && f.hash !== frames[i - 1].hash), 'the canvas pixels changed between updates');
  const stats = await page.textContent('#job-stats [data-stat=passes]');
  check(stats.trim() === '4 / 4', `progress shows passes 4 / 4 (${stats})`);
  check(Number(await page.getAttribute('#job-progress', 'value')) === 4, 'progress bar full');

  // Exposure is applied in the browser: +2 EV brightens the canvas.
  const mean = () => page.evaluate(() => {
    const c = document.getElementById('view-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let s = 0;
    for (let i = 0; i < d.length; i += 4) s += d[i] + d[i + 1] + d[i + 2];
    return s / d.length;
  });
  const before = await mean();
  await page.fill('#exposure', '2');
  await page.dispatchEvent('#exposure', 'input');
  const after = await mean();
  check(after > before * 1.2, `exposure +2 EV brightens the canvas (${before.toFixed(1)} → ${after.toFixed(1)})`);
  await page.fill('#exposure', '0');
  await page.dispatchEvent('#exposure', 'input');

  // Downloads equal the API's result files.
  for (const kind of ['png', 'exr']) {
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click(`#job-rows tr[data-id="${job1}"] button[data-action=${kind}]`),
    ]);
    const got = readFileSync(await download.path());
    const want = await apiGet(url, `/api/v1/jobs/${job1}/result.${kind}`, 'bytes');
    check(got.length > 0 && got.equals(want), `downloaded result.${kind} (${got.length} bytes) equals the API's`);
  }
  const shotTiny = join(ARTIFACTS, 'e2e-done.png');
  await page.screenshot({ path: shotTiny, fullPage: true });

  // Job 2: long enough to be cancelled while it renders or waits.
  await page.fill('#job-name', 'e2e cancel me');
  await page.fill('#set-passes', '100000');
  await page.click('#render');
  const job2 = await waitFor('job 2', async () => {
    const id = await page.getAttribute('#watch', 'data-job');
    return id !== job1 && id;
  });
  log(`job 2: ${job2}`);
  await page.click(`#job-rows tr[data-id="${job2}"] button[data-action=cancel]`);
  await page.waitForSelector(`#job-rows tr[data-id="${job2}"][data-state=cancelled]`, { timeout: 20000 });
  check((await apiGet(url, `/api/v1/jobs/${job2}`)).state === 'cancelled', 'job 2 cancelled (API agrees)');
  await waitFor('the cancelled job\'s stream to close', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'closed', 15000);

  // Keyboard: the viewport takes focus and zooms with "+".
  await page.focus('#viewport');
  await page.keyboard.press('+');
  check((await page.textContent('#zoom-value')) === '200%', 'keyboard "+" zooms the viewport');
  await page.keyboard.press('0');

  const shot = join(ARTIFACTS, 'e2e.png');
  await page.screenshot({ path: shot, fullPage: true });
  log(`screenshots: ${shotTiny}, ${shot}`);
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? `: ${consoleErrors.join(' | ')}` : ''}`);
}

try {
  await main();
} catch (e) {
  failed = true;
  console.error(`FAILED: ${e.stack || e}`);
  for (const [name, text] of Object.entries(logs)) console.error(`--- ${name} log (tail) ---\n${text.slice(-4000)}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  for (const c of children) if (c.exitCode === null) c.kill('SIGTERM');
  await Promise.all(children.map((c) => (c.exitCode === null ? new Promise((r) => c.on('exit', r)) : null)));
  try {
    writeFileSync(join(ARTIFACTS, 'e2e-logs.txt'), Object.entries(logs).map(([n, t]) => `--- ${n}\n${t}`).join('\n'));
  } catch {
    // the artifacts folder may not exist if the start failed
  }
  rmSync(tmp, { recursive: true, force: true });
  log(failed ? 'Browser.EndToEnd: FAILED' : 'Browser.EndToEnd: passed');
  process.exit(failed ? 1 : 0);
}

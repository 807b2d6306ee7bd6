// The interactive preview (issue 15) in Debian's chromium, driven by playwright-core,
// against the real photonfarm-server and a real worker (llvmpipe without a GPU), at
// 320x240. Drags the canvas (orbit), right-drags (pan), turns the wheel (dolly) and
// presses arrow keys (pan, shift: orbit), checks that the canvas pixels change after
// each move, and prints the latency from the move (the first pointer, wheel or key
// event) to the first canvas frame of the new view with changed pixels, median and
// p95, for PHOTONFARM_MOVES moves from rest (each view has its passes first) and
// PHOTONFARM_BUSY_MOVES moves made while the view refines (right after its first full
// pass) — printed, not asserted (timings on a shared machine). Then the pick target,
// "render this view", the camera as JSON, and the end of the job.
// Registered with CTest as Browser.Interactive (tests/CMakeLists.txt).
//
//   PHOTONFARM_SERVER=build/server/photonfarm-server PHOTONFARM_BIN=build/worker/photonfarm \
//     node tests/browser/interactive.mjs
//
// Exit 77 (CTest: skipped) only when tests/browser/node_modules is missing.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

import { ARTIFACTS, BIN, SERVER, check, launchChromium, log, repo, run, start, tmp, waitFor } from './harness.mjs';

const MOVES = Number(process.env.PHOTONFARM_MOVES || 10);
const BUSY_MOVES = Number(process.env.PHOTONFARM_BUSY_MOVES || 6);
const CLIENT = 'live-client-token';
const WORKER = 'live-worker-token';

function percentile(sorted, p) {
  return sorted[Math.min(sorted.length - 1, Math.ceil((p / 100) * sorted.length) - 1)];
}

async function main() {
  mkdirSync(ARTIFACTS, { recursive: true });
  const portFile = join(tmp, 'port');
  start('server', SERVER, [
    '--data', join(tmp, 'data'), '--port', '0', '--port-file', portFile, '--web', join(repo, 'web'),
    '--client-token', CLIENT, '--worker-token', WORKER, '--interactive-idle-seconds', '120',
  ]);
  const port = await waitFor('the server port file', () => existsSync(portFile) && readFileSync(portFile, 'utf8').trim());
  const url = `http://127.0.0.1:${port}`;
  await waitFor('/healthz', () => fetch(`${url}/healthz`).then((r) => r.ok, () => false));
  start('worker', BIN, [
    'worker', '--server', url, '--token', WORKER, '--name', 'live-worker', '--cache-dir', join(tmp, 'cache'),
    '--poll-seconds', '1', '--tile-size', '32',
  ]);

  const browser = await launchChromium();
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: url });
  const page = await context.newPage();
  const consoleErrors = [];
  page.on('console', (m) => m.type() === 'error' && consoleErrors.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));

  await page.goto(url + '/');
  await page.waitForSelector('#set-width');
  await page.fill('#token', CLIENT);
  await page.click('#token-form button[type=submit]');
  await page.setInputFiles('#scene-file', join(repo, 'scenes', 'cornell_box.glb'));
  await page.waitForSelector('#scene-summary dd[data-field=triangles]');
  for (const [k, v] of Object.entries({ width: 320, height: 240, passes: 4, photons: 20000 }))
    await page.fill(`#set-${k}`, String(v));
  await page.click('#explore');
  await waitFor('the worker\'s view and the first frame', () =>
    page.evaluate(() => window.photonfarm.live.log.length > 0 && /drag to orbit/.test(document.getElementById('live-state').textContent)),
  120000);
  const job = await page.evaluate(() => window.photonfarm.live.job.id);
  log(`interactive job ${job}`);

  // A view has converged when its last pass is drawn and no frame came for 300 ms.
  // (And every camera the page moved to is acknowledged: nothing in flight.)
  const converged = (view) => waitFor(`view ${view} at its 4 passes`, () => page.evaluate((v) => {
    const live = window.photonfarm.live;
    const last = live.log[live.log.length - 1];
    return !live.sending && !live.dirty && last && last.view >= v && last.view === live.version &&
      last.pass >= 4 && performance.now() - last.at > 300;
  }, view), 60000);
  await converged(0);
  // The canvas shows the box: lit pixels, not a black or blank canvas.
  const brightness = () => page.evaluate(() => {
    const c = document.getElementById('live-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let sum = 0, lit = 0;
    for (let i = 0; i < d.length; i += 4) {
      const v = d[i] + d[i + 1] + d[i + 2];
      sum += v;
      if (v > 24) lit += 1;
    }
    return { mean: sum / (3 * c.width * c.height), lit: (4 * lit) / d.length };
  });
  const lit0 = await brightness();
  await page.locator('#live-canvas').screenshot({ path: join(ARTIFACTS, 'interactive-start.png') });
  check(lit0.mean > 5 && lit0.lit > 0.2, `the first view is lit (mean ${lit0.mean.toFixed(1)}, ${(100 * lit0.lit).toFixed(0)}% lit)`);

  // Watches the canvas: the time of the first input event on it and of the first
  // animation frame that shows a newer view with pixels that differ from what was shown
  // before the move.
  const arm = () => page.evaluate(() => {
    const canvas = document.getElementById('live-canvas');
    const hashOf = () => {
      const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      let h = 2166136261;
      for (let i = 0; i < d.length; i += 4) h = Math.imul(h ^ (d[i] | (d[i + 1] << 8) | (d[i + 2] << 16)), 16777619);
      return h >>> 0;
    };
    // Changed pixels of a newer view than the one shown: a refinement of the old view
    // changes pixels too, and does not count.
    const live = window.photonfarm.live;
    const lat = { moveAt: null, changedAt: null, base: hashOf(), view: live.drawnView };
    window.__lat = lat;
    const first = (e) => { if (lat.moveAt === null) lat.moveAt = e.timeStamp; };
    for (const type of ['pointermove', 'wheel', 'keydown']) canvas.addEventListener(type, first, { capture: true, once: true });
    const tick = () => {
      if (lat.moveAt !== null && live.drawnView > lat.view && hashOf() !== lat.base) {
        lat.changedAt = performance.now();
        return;
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });

  const box = await page.locator('#live-canvas').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  // One move of kind orbit, pan, dolly or keys (by i); resolves to the latency from its
  // first input event to the first animation frame with changed canvas pixels.
  const move = async (i) => {
    const kind = ['orbit', 'pan', 'dolly', 'keys'][i % 4];
    // Every other round of four goes back the other way: the camera stays on the box.
    const sign = Math.floor(i / 4) % 2 ? -1 : 1;
    if (kind === 'keys') {
      await page.focus('#live-canvas');
      await arm();
      await page.keyboard.press(sign > 0 ? 'Shift+ArrowRight' : 'ArrowLeft');  // orbit, or pan
    } else if (kind === 'dolly') {
      await page.mouse.move(cx, cy);
      await arm();
      await page.mouse.wheel(0, -120 * sign);
    } else {
      await page.mouse.move(cx, cy);
      await arm();  // the hover move above is not the move measured
      await page.mouse.down({ button: kind === 'pan' ? 'right' : 'left' });
      await page.mouse.move(cx + 12 * sign, cy + 3 * sign, { steps: 4 });
      await page.mouse.up({ button: kind === 'pan' ? 'right' : 'left' });
    }
    const lat = await waitFor(`changed pixels after move ${i + 1} (${kind})`, () =>
      page.evaluate(() => (window.__lat.changedAt !== null ? window.__lat : null)), 30000, 10);
    return { kind, ms: lat.changedAt - lat.moveAt };
  };
  const summary = (ms) => {
    const sorted = [...ms].sort((a, b) => a - b);
    return { median: percentile(sorted, 50), p95: percentile(sorted, 95) };
  };

  // Moves from rest: each view has its passes before the next move.
  const latencies = [];
  let view = 0;
  for (let i = 0; i < MOVES; ++i) {
    const { kind, ms } = await move(i);
    latencies.push(ms);
    await converged(view + 1);
    const newest = await page.evaluate(() => window.photonfarm.live.version);
    check(newest > view, `move ${i + 1} (${kind}): camera version ${newest}, pixels changed after ${ms.toFixed(0)} ms`);
    view = newest;
  }
  const { median, p95 } = summary(latencies);
  console.log(`INTERACTIVE LATENCY: move to changed canvas pixels over ${MOVES} moves at 320x240: ` +
    `median ${median.toFixed(0)} ms, p95 ${p95.toFixed(0)} ms (all: ${latencies.map((l) => l.toFixed(0)).join(', ')})`);

  // Moves while the view refines: each as soon as the current view's first full pass
  // is drawn, with its other passes to come (the worker is in its second pass, which
  // ends before the move is served), so no view converges in between.
  const busy = [], passMs = [];
  for (let i = 0; i < BUSY_MOVES; ++i) {
    const current = await waitFor('every camera acknowledged', () => page.evaluate(() => {
      const live = window.photonfarm.live;
      return !live.sending && !live.dirty && live.version;
    }), 30000, 5);
    const firstPass = await waitFor(`view ${current}'s first full pass`, () => page.evaluate((v) => {
      const log = window.photonfarm.live.log;
      return log.find((f) => f.view === v && f.pass === 1);
    }, current), 60000, 2);
    const { kind, ms } = await move(MOVES + i);
    busy.push(ms);
    // The pass it waited for: from the view's first full frame to its second, if any.
    const second = await page.evaluate((v) => window.photonfarm.live.log.find((f) => f.view === v && f.pass === 2), current);
    if (second) passMs.push(second.at - firstPass.at);
    log(`move ${MOVES + i + 1} (${kind}) while view ${current} refines: pixels changed after ${ms.toFixed(0)} ms`);
  }
  await converged(await page.evaluate(() => window.photonfarm.live.version));
  const busyStats = summary(busy);
  if (BUSY_MOVES > 0)
    console.log(`INTERACTIVE LATENCY (moves while refining): over ${BUSY_MOVES} moves at 320x240: ` +
      `median ${busyStats.median.toFixed(0)} ms, p95 ${busyStats.p95.toFixed(0)} ms ` +
      `(all: ${busy.map((l) => l.toFixed(0)).join(', ')}; full passes took ${passMs.map((l) => l.toFixed(0)).join(', ')} ms)`);
  writeFileSync(join(ARTIFACTS, 'interactive-latency.json'),
    JSON.stringify({ moves: MOVES, median, p95, latencies, busyMoves: BUSY_MOVES, busy, busyStats, passMs }));
  await page.locator('#live-canvas').screenshot({ path: join(ARTIFACTS, 'interactive-moved.png') });
  const moved = await brightness();
  // The moves go back and forth about the box: the last view still sees it lit.
  check(moved.mean > 5 && moved.lit > 0.2, `the view after the moves is lit (mean ${moved.mean.toFixed(1)}, ${(100 * moved.lit).toFixed(0)}% lit)`);

  // Frames never mix views: the log's views never go back.
  const drawn = await page.evaluate(() => window.photonfarm.live.log);
  check(drawn.every((f, i) => i === 0 || f.view >= drawn[i - 1].view), `${drawn.length} frames drawn, views in order`);

  // Double-click: the target becomes the surface point the worker's pick ray hits.
  const before = await page.evaluate(() => window.photonfarm.live.controls.target.slice());
  const picked = page.waitForResponse((r) => r.url().endsWith(`/jobs/${job}/pick`));
  await page.mouse.dblclick(cx + 30, cy + 20);
  const pickReply = await (await picked).json();
  check(Array.isArray(pickReply.hit) && pickReply.hit.length === 3, `pick hit ${JSON.stringify(pickReply.hit)}`);
  const after = await page.evaluate(() => window.photonfarm.live.controls.target.slice());
  check(after.every((v, k) => Math.abs(v - pickReply.hit[k]) < 1e-9) && after.some((v, k) => v !== before[k]),
    'the orbit target is the picked point');

  // The camera as JSON and as a batch job's camera transform and field of view, zoomed
  // in first ('[' narrows the field of view) so the batch must carry the zoom.
  const yfovBefore = await page.evaluate(() => window.photonfarm.live.controls.yfov);
  await page.keyboard.press(']');
  await page.click('#live-copy');
  const copied = JSON.parse(await page.inputValue('#live-json'));
  check(Array.isArray(copied.cameraTransform) && copied.cameraTransform.length === 16, 'camera copied as JSON');
  check(Math.abs(copied.yfov - 0.9 * yfovBefore) < 1e-6, `the copied field of view is the zoomed one (${copied.yfov})`);
  const created = page.waitForResponse((r) => r.url().endsWith('/api/v1/jobs') && r.request().method() === 'POST');
  await page.click('#live-render');
  const batchJob = await (await created).json();
  check(JSON.stringify(batchJob.settings.cameraTransform) === JSON.stringify(copied.cameraTransform) &&
    batchJob.settings.yfov === copied.yfov && !batchJob.interactive,
    `"render this view" queued ${batchJob.id} with the current camera transform and field of view`);

  await page.click('#live-end');
  const ended = await waitFor('the job to end', async () => {
    const r = await fetch(`${url}/api/v1/jobs/${job}`, { headers: { Authorization: `Bearer ${CLIENT}` } });
    const j = await r.json();
    return j.state === 'cancelled' && j;
  });
  check(ended.state === 'cancelled', 'End cancels the interactive job');
  await page.screenshot({ path: join(ARTIFACTS, 'interactive.png'), fullPage: true });
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? `: ${consoleErrors.join(' | ')}` : ''}`);
}

await run('Browser.Interactive', main);

// End-to-end test of the web client (web/) in Debian's chromium, driven by
// playwright-core, against the real photonfarm-server and a real worker (llvmpipe
// without a GPU). Registered with CTest as Browser.EndToEnd (tests/CMakeLists.txt).
//
//   PHOTONFARM_SERVER=build/server/photonfarm-server PHOTONFARM_BIN=build/worker/photonfarm \
//     node tests/browser/e2e.mjs
//
// Exit 77 (CTest: skipped) only when tests/browser/node_modules is missing
// (`npm ci --prefix tests/browser` installs it); anything else that goes wrong fails.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

import { ARTIFACTS, BIN, SERVER, check, launchChromium, log, logs, repo, run, start, tmp, waitFor } from './harness.mjs';

// The server side of multipart .gltf uploads is the trust branch's; until it merges,
// today's server refuses them and the step checks the request and the readable refusal.
const SERVER_TAKES_MULTIPART = true; // the lead flips this when the trust branch merges
const CLIENT = 'e2e-client-token';
const WORKER = 'e2e-worker-token';

async function apiGet(url, path, as = 'json') {
  const res = await fetch(url + path, { headers: { Authorization: `Bearer ${CLIENT}` } });
  if (!res.ok) throw new Error(`GET ${path}: HTTP ${res.status} ${await res.text()}`);
  return as === 'json' ? res.json() : Buffer.from(await res.arrayBuffer());
}

async function main() {
  mkdirSync(ARTIFACTS, { recursive: true });

  // The server on a free port, with tokens (so the page's bearer token path is tested);
  // the reconnect step kills it and starts it again on the same port and data.
  const portFile = join(tmp, 'port');
  const serverArgs = (port) => [
    '--data', join(tmp, 'data'), '--port', String(port), '--port-file', portFile, '--web', join(repo, 'web'),
    '--client-token', CLIENT, '--worker-token', WORKER, '--preview-interval-ms', '0',
  ];
  let server = start('server', SERVER, serverArgs(0));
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
    '--preview-every', '0', '--poll-seconds', '2', '--tile-size', '16',
  ]);

  const browser = await launchChromium();
  const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 1000 } });
  const page = await context.newPage();
  const consoleErrors = [];
  // Expected while the server is down on purpose (the reconnect step) or while the
  // server still refuses multipart uploads; anything else is a failure.
  let offline = false;
  const expected = (m) =>
    (offline && /ERR_CONNECTION_REFUSED|ERR_CONNECTION_RESET|ERR_INCOMPLETE_CHUNKED_ENCODING|ERR_EMPTY_RESPONSE/.test(m.text())) ||
    (!SERVER_TAKES_MULTIPART && /\/api\/v1\/scenes$/.test(m.location().url || '') && /status of 4\d\d/.test(m.text()));
  page.on('console', (m) => m.type() === 'error' && !expected(m) && consoleErrors.push(`console: ${m.text()}`));
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));

  const t0 = Date.now();
  await page.goto(url + '/');
  await page.waitForSelector('#set-width');
  log(`page and settings form ready in ${Date.now() - t0} ms`);
  // First paint on loopback, from the Performance API (the goal is under a second).
  const paint = await page.evaluate(() => {
    const p = performance.getEntriesByName('first-contentful-paint')[0] || performance.getEntriesByType('paint')[0];
    const nav = performance.getEntriesByType('navigation')[0];
    return { fcp: p ? p.startTime : NaN, domContentLoaded: nav ? nav.domContentLoadedEventEnd : NaN };
  });
  console.log(`FIRST PAINT: first-contentful-paint ${paint.fcp.toFixed(0)} ms, DOMContentLoaded ${paint.domContentLoaded.toFixed(0)} ms (loopback)`);
  check(paint.fcp > 0 && paint.fcp < 5000, `first contentful paint within 5 s (${paint.fcp.toFixed(0)} ms)`);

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

  // Job 1: the tiny render, watched to the end. Enough passes that the job outlives the
  // browser's first tile fetch on a fast, idle machine too (4 passes once finished before
  // the second fetch, so only the final frame was drawn).
  const PASSES1 = 32;
  await page.fill('#job-name', 'e2e tiny');
  for (const [k, v] of Object.entries({ width: 64, height: 48, passes: PASSES1, photons: 20000 })) await page.fill(`#set-${k}`, String(v));
  const submitted = Date.now();
  await page.click('#render');
  const job1 = await waitFor('the watch view', () => page.getAttribute('#watch', 'data-job'));
  log(`job 1: ${job1}`);
  await waitFor('the first tiles of job 1', async () => Number(await page.getAttribute('#view-canvas', 'data-frames')) > 0, 60000, 20);
  console.log(`FIRST TILES: on the canvas ${Date.now() - submitted} ms after Render (scheduling, scene load, shader compile, pass 1)`);
  await page.waitForSelector(`#job-rows tr[data-id="${job1}"][data-state=done]`, { timeout: 60000 });
  await waitFor('the connection to close', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'closed');
  const frames = await page.evaluate(() => window.__frames);
  log(`frames drawn: ${JSON.stringify(frames)}`);
  check(frames.length >= 2, `at least two tile updates drawn on the canvas (${frames.length})`);
  const passesDrawn = new Set(frames.map((f) => f.passes));
  check(passesDrawn.size >= 2, `tiles of at least two passes drawn (${[...passesDrawn].join(', ')})`);
  check(requests.some((u) => /\/tiles\?since=\d+$/.test(u)), 'tiles fetched with ?since=');
  check(!requests.some((u) => u.endsWith('/preview.png')), 'the canvas needs no preview PNG');
  check(frames.every((f) => f.width === 64 && f.height === 48), 'canvas at the image\'s real size, 64×48');
  check(frames.every((f) => f.mean > 5 && f.lit > 0.2), 'every drawn frame is non-black');
  check(frames.some((f, i) => i > 0 && f.hash !== frames[i - 1].hash), 'the canvas pixels changed between updates');
  const stats = await page.textContent('#job-stats [data-stat=passes]');
  check(stats.trim() === `${PASSES1} / ${PASSES1}`, `progress shows passes ${PASSES1} / ${PASSES1} (${stats})`);
  check(Number(await page.getAttribute('#job-progress', 'value')) === PASSES1, 'progress bar full');

  // Exposure is applied in the browser: +2 EV brightens the canvas.
  const mean = () => page.evaluate(() => {
    const c = document.getElementById('view-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let s = 0;
    for (let i = 0; i < d.length; i += 4) s += d[i] + d[i + 1] + d[i + 2];
    return s / d.length;
  });
  // The canvas repaints from the tile worker's memory; its repaint requests are
  // numbered (data-requested) and the one on the canvas named (data-repainted), so an
  // earlier repaint still in flight (the exposure field sends more than one) is not
  // taken for the newest.
  const retone = async (fn) => {
    const attr = async (name) => Number((await page.getAttribute('#view-canvas', name)) || 0);
    const n = await attr('data-requested');
    await fn();
    await waitFor('the canvas to repaint with the newest settings', async () => {
      const requested = await attr('data-requested');
      return requested > n && (await attr('data-repainted')) === requested;
    });
  };
  const setExposure = (v) => retone(async () => {
    await page.fill('#exposure', v);
    await page.dispatchEvent('#exposure', 'input');
  });
  const before = await mean();
  const requestsBefore = requests.length;
  await setExposure('2');
  const after = await mean();
  check(after > before * 1.2, `exposure +2 EV brightens the canvas (${before.toFixed(1)} → ${after.toFixed(1)})`);
  await retone(() => page.selectOption('#tone-curve', 'aces'));
  const aces = await mean();
  check(Math.abs(aces - after) > 1, `the ACES curve changes the pixels (${after.toFixed(1)} → ${aces.toFixed(1)})`);
  await retone(() => page.selectOption('#tone-curve', 'clamp'));
  await setExposure('0');
  check(Math.abs((await mean()) - before) < 0.01, 'exposure 0 and clamp give the first pixels back');
  // (The job list refreshes itself meanwhile; nothing that carries pixels may be asked for.)
  const pixelRequests = requests.slice(requestsBefore).filter((u) => /\/tiles|\.png$|\.exr$/.test(u));
  check(pixelRequests.length === 0, `exposure and tone curve fetched no pixels (${pixelRequests.join(', ') || 'none'})`);

  // Compare with an earlier pass: other pixels, then the current ones again. Pixels, not
  // the mean: two late passes of a converging image can have the same mean to 0.01.
  const pixelHash = () => page.evaluate(() => {
    const c = document.getElementById('view-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let hash = 2166136261;
    for (let i = 0; i < d.length; i += 4) hash = Math.imul(hash ^ (d[i] | (d[i + 1] << 8) | (d[i + 2] << 16)), 16777619);
    return hash >>> 0;
  });
  const currentPixels = await pixelHash();
  check(!(await page.isDisabled('#compare')), 'the compare toggle is enabled after several passes');
  await retone(() => page.check('#compare'));
  const showing = await page.getAttribute('#view-canvas', 'data-showing');
  check(showing.startsWith('pass ') && (await pixelHash()) !== currentPixels,
    `compare shows ${showing}, whose pixels differ from the current image's`);
  await retone(() => page.uncheck('#compare'));
  check((await page.getAttribute('#view-canvas', 'data-showing')) === 'current' && (await pixelHash()) === currentPixels,
    'unchecked: the current image again, pixel for pixel');

  // The canvas from tiles is the result: the tone-mapped PNG to within rounding.
  const canvasVsPng = async (job) =>
    page.evaluate(async ({ job, token }) => {
      const res = await fetch(`/api/v1/jobs/${job}/result.png`, { headers: { Authorization: `Bearer ${token}` } });
      const bitmap = await createImageBitmap(await res.blob());
      const off = new OffscreenCanvas(bitmap.width, bitmap.height);
      const octx = off.getContext('2d');
      octx.drawImage(bitmap, 0, 0);
      const want = octx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      const c = document.getElementById('view-canvas');
      const got = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      if (got.length !== want.length) return 999;
      let worst = 0;
      for (let i = 0; i < got.length; ++i) worst = Math.max(worst, Math.abs(got[i] - want[i]));
      return worst;
    }, { job, token: CLIENT });
  const worst1 = await canvasVsPng(job1);
  check(worst1 <= 2, `canvas (tiles, tone-mapped in the browser) equals result.png within 2/255 (worst ${worst1})`);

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

  // Job 3: the event stream drops mid-job — the server is killed (-9) and started
  // again on the same port and data; the page reconnects with Last-Event-ID, receives
  // every event exactly once, and the canvas catches up with the tiles it missed.
  await page.evaluate(() => {
    window.__events = [];
    document.getElementById('watch').addEventListener('job-event', (e) => window.__events.push(e.detail));
  });
  await page.fill('#job-name', 'e2e reconnect');
  await page.fill('#set-passes', '80');
  await page.click('#render');
  const job3 = await waitFor('job 3', async () => {
    const id = await page.getAttribute('#watch', 'data-job');
    return id !== job1 && id;
  });
  await waitFor('job 3\'s first tiles', async () => Number(await page.getAttribute('#view-canvas', 'data-frames')) > 0, 60000);
  offline = true;
  server.kill('SIGKILL');
  await new Promise((r) => (server.exitCode !== null || server.signalCode !== null ? r() : server.on('exit', r)));
  await waitFor('the page to notice the drop', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'reconnecting', 10000);
  const seenOffline = await page.evaluate(() => window.__events.length);
  await new Promise((r) => setTimeout(r, 1000));
  server = start('server-again', SERVER, serverArgs(port));
  await waitFor('the restarted server', () => fetch(`${url}/healthz`).then((r) => r.ok, () => false));
  await waitFor('the page to reconnect', async () => (await page.getAttribute('#conn-state', 'data-state')) !== 'reconnecting', 20000);
  offline = false;
  await page.waitForSelector(`#job-rows tr[data-id="${job3}"][data-state=done]`, { timeout: 90000 });
  await waitFor('job 3\'s stream to close', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'closed', 20000);
  const got = (await page.evaluate(() => window.__events)).filter((e) => e.job === job3).map((e) => Number(e.id));
  const all = (await (await fetch(`${url}/api/v1/jobs/${job3}/events`, { headers: { Authorization: `Bearer ${CLIENT}` } })).text())
    .split('\n').filter((l) => l.startsWith('id: ')).map((l) => Number(l.slice(4)));
  check(got.length > seenOffline, `events kept coming after the reconnect (${seenOffline} before the drop, ${got.length} in all)`);
  check(JSON.stringify(got) === JSON.stringify(all), `every event of job 3 received once, in order, across the drop (${all.length})`);
  const lastVersion = Math.max(...(await (async () => {
    const text = await (await fetch(`${url}/api/v1/jobs/${job3}/events`, { headers: { Authorization: `Bearer ${CLIENT}` } })).text();
    return text.split('\n').filter((l) => l.startsWith('data: ') && l.includes('"tileSize"')).map((l) => JSON.parse(l.slice(6)).version);
  })()));
  await waitFor('the canvas to catch up', async () => Number(await page.getAttribute('#view-canvas', 'data-tile-version')) === lastVersion, 10000);
  const worst3 = await canvasVsPng(job3);
  check(worst3 <= 2, `after the reconnect the canvas caught up with the result (tile version ${lastVersion}, worst ${worst3}/255)`);

  // Job 2: long enough to be cancelled while it renders or waits.
  await page.fill('#job-name', 'e2e cancel me');
  await page.fill('#set-passes', '100000');
  await page.click('#render');
  const job2 = await waitFor('job 2', async () => {
    const id = await page.getAttribute('#watch', 'data-job');
    return id !== job1 && id !== job3 && id;
  });
  log(`job 2: ${job2}`);
  await page.click(`#job-rows tr[data-id="${job2}"] button[data-action=cancel]`);
  await page.waitForSelector(`#job-rows tr[data-id="${job2}"][data-state=cancelled]`, { timeout: 20000 });
  check((await apiGet(url, `/api/v1/jobs/${job2}`)).state === 'cancelled', 'job 2 cancelled (API agrees)');
  await waitFor('the cancelled job\'s stream to close', async () => (await page.getAttribute('#conn-state', 'data-state')) === 'closed', 15000);

  // A .gltf with its .bin, as multipart/form-data: from the multiple-file picker and
  // from the folder picker (filenames relative to the picked folder).
  const folder = join(tmp, 'box');
  mkdirSync(folder, { recursive: true });
  for (const f of ['cornell_box.gltf', 'cornell_box.bin']) writeFileSync(join(folder, f), readFileSync(join(repo, 'scenes', f)));
  // The parts the page puts in its FormData (Playwright does not expose file bodies).
  await page.evaluate(() => {
    const original = window.fetch;
    window.__formParts = [];
    window.fetch = (input, init = {}) => {
      if (init.body instanceof FormData) window.__formParts.push([...init.body.entries()].map(([k, v]) => `${k}=${v.name}`));
      return original(input, init);
    };
  });
  for (const [input, files] of [['#scene-file', ['cornell_box.gltf', 'cornell_box.bin'].map((f) => join(folder, f))], ['#scene-folder', folder]]) {
    const [upload] = await Promise.all([
      page.waitForRequest((r) => r.url().endsWith('/api/v1/scenes') && r.method() === 'POST'),
      page.setInputFiles(input, files),
    ]);
    const type = upload.headers()['content-type'] || '';
    const parts = (await page.evaluate(() => window.__formParts.pop())).sort();
    check(type.startsWith('multipart/form-data') && JSON.stringify(parts) === JSON.stringify(['file=cornell_box.bin', 'file=cornell_box.gltf']),
      `${input}: multipart/form-data with parts ${parts.join(', ')}`);
    if (SERVER_TAKES_MULTIPART) {
      await page.waitForSelector('#scene-summary dd[data-field=triangles]');
      check(Number(await page.textContent('#scene-summary dd[data-field=triangles]')) === triangles, `${input}: the server found the same scene`);
    } else {
      await waitFor('the refusal message', async () => /Upload of cornell_box\.gltf with 1 other file\(s\) failed: .*\[HTTP 4\d\d/.test(await page.textContent('#messages')));
      check(true, `${input}: today's server refuses multipart; the page says so readably`);
      await page.evaluate(() => document.getElementById('messages').replaceChildren());
    }
  }

  // A link to one job, /#job=ID (the Blender add-on's "Open in Browser"), opens that job
  // in the watch view of a page of its own (the token is in localStorage), its canvas
  // painted from the job's tiles; a new hash switches to the job it names.
  const linked = await context.newPage();
  linked.on('pageerror', (e) => consoleErrors.push(`linked page error: ${e.message}`));
  await linked.goto(`${url}/#job=${job1}`);
  await waitFor('the linked job in the watch view', async () => (await linked.getAttribute('#watch', 'data-job')) === job1);
  await waitFor('the linked job\'s tiles', async () => Number(await linked.getAttribute('#view-canvas', 'data-frames')) > 0, 20000);
  check((await linked.textContent('#job-stats [data-stat=passes]')).trim() === `${PASSES1} / ${PASSES1}`, `/#job=${job1} opens job 1, done`);
  await linked.evaluate((id) => { location.hash = `job=${id}`; }, job3);
  await waitFor('the hash\'s job', async () => (await linked.getAttribute('#watch', 'data-job')) === job3);
  check(true, `a new hash (#job=${job3}) watches job 3`);
  await linked.close();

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

await run('Browser.EndToEnd', main, () =>
  writeFileSync(join(ARTIFACTS, 'e2e-logs.txt'), Object.entries(logs).map(([n, t]) => `--- ${n}\n${t}`).join('\n')));

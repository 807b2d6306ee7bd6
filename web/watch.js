// The watch view of one job: its events (events.js), the progressive tiles drawn as
// `tiles` events announce them (fetched with ?since=, decoded and tone-mapped off the
// main thread by tile_worker.js) at the image's real size with zoom and pan, exposure
// and tone curve applied in the browser to the linear tiles, progress with passes /
// samples per pixel / photons / elapsed / ETA, the error plot, and a toggle that shows
// an earlier pass instead of the current one.
import { api, authHeaders, describeError } from './api.js';
import { JobEvents } from './events.js';
import { drawErrorPlot } from './plot.js';

const TERMINAL = new Set(['done', 'failed', 'cancelled']);

export function formatSeconds(s) {
  if (!Number.isFinite(s) || s < 0) return '–';
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${Math.round(s % 60)} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

export class WatchView {
  constructor(el, { onError, onJobChanged }) {
    this.el = el;
    this.onError = onError;
    this.onJobChanged = onJobChanged;
    this.canvas = el.querySelector('#view-canvas');
    this.ctx = this.canvas.getContext('2d', { willReadFrequently: true });
    this.viewport = el.querySelector('#viewport');
    this.exposure = el.querySelector('#exposure');
    this.exposureOut = el.querySelector('#exposure-value');
    this.curve = el.querySelector('#tone-curve');
    this.compare = el.querySelector('#compare');
    this.comparePass = el.querySelector('#compare-pass');
    this.conn = el.querySelector('#conn-state');
    this.progress = el.querySelector('#job-progress');
    this.stats = el.querySelector('#job-stats');
    this.title = el.querySelector('#watch-title');
    this.plot = el.querySelector('#error-plot');
    this.job = null;
    this.stream = null;
    this.gen = 0;            // one per watched job: replies of the tile worker for an older one are dropped
    this.tileVersion = 0;    // the newest tile version drawn or in flight
    this.wantVersion = 0;    // the newest one an event announced
    this.framePasses = [];   // passes of the frames the tile worker keeps, oldest first
    this.frameCount = 0;
    this.tileWorker = new Worker('tile_worker.js');
    this.tileWorker.onmessage = (e) => this.onTileWorker(e.data);
    this.tileWorker.onerror = (e) => this.onError(`Tile decoder: ${e.message}`);
    this.zoom = 1;
    this.pan = { x: 0, y: 0 };
    this.points = [];
    this.setupControls();
    this.tick = setInterval(() => this.renderStats(), 500);
  }

  setupControls() {
    const redraw = () => {
      this.exposureOut.textContent = `${Number(this.exposure.value).toFixed(1)} EV`;
      this.draw();
    };
    this.exposure.addEventListener('input', redraw);
    this.curve.addEventListener('change', redraw);
    this.compare.addEventListener('change', () => this.draw());
    this.comparePass.addEventListener('change', () => this.draw());
    this.el.querySelector('#zoom-in').addEventListener('click', () => this.zoomBy(2));
    this.el.querySelector('#zoom-out').addEventListener('click', () => this.zoomBy(0.5));
    this.el.querySelector('#zoom-reset').addEventListener('click', () => this.resetView());

    const vp = this.viewport;
    vp.addEventListener(
      'wheel',
      (e) => {
        e.preventDefault();
        const r = vp.getBoundingClientRect();
        this.zoomBy(e.deltaY < 0 ? 1.25 : 0.8, e.clientX - r.left, e.clientY - r.top);
      },
      { passive: false },
    );
    let drag = null;
    vp.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX - this.pan.x, y: e.clientY - this.pan.y };
      vp.setPointerCapture(e.pointerId);
    });
    vp.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.pan = { x: e.clientX - drag.x, y: e.clientY - drag.y };
      this.applyTransform();
    });
    vp.addEventListener('pointerup', () => (drag = null));
    vp.addEventListener('keydown', (e) => {
      const step = 32;
      const moves = { ArrowLeft: [step, 0], ArrowRight: [-step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
      if (moves[e.key]) {
        this.pan.x += moves[e.key][0];
        this.pan.y += moves[e.key][1];
        this.applyTransform();
      } else if (e.key === '+' || e.key === '=') this.zoomBy(2);
      else if (e.key === '-') this.zoomBy(0.5);
      else if (e.key === '0') this.resetView();
      else return;
      e.preventDefault();
    });
  }

  zoomBy(f, cx, cy) {
    const r = this.viewport.getBoundingClientRect();
    cx = cx ?? r.width / 2;
    cy = cy ?? r.height / 2;
    const z = Math.min(Math.max(this.zoom * f, 0.125), 32);
    // Keep the point under (cx, cy) where it is.
    this.pan.x = cx - ((cx - this.pan.x) * z) / this.zoom;
    this.pan.y = cy - ((cy - this.pan.y) * z) / this.zoom;
    this.zoom = z;
    this.applyTransform();
  }

  resetView() {
    this.zoom = 1;
    const r = this.viewport.getBoundingClientRect();
    this.pan = {
      x: Math.max(0, (r.width - this.canvas.width) / 2),
      y: Math.max(0, (r.height - this.canvas.height) / 2),
    };
    this.applyTransform();
  }

  applyTransform() {
    this.canvas.style.transform = `translate(${this.pan.x}px, ${this.pan.y}px) scale(${this.zoom})`;
    this.el.querySelector('#zoom-value').textContent = `${Math.round(this.zoom * 100)}%`;
  }

  async watch(job) {
    this.stop();
    this.job = job;
    this.el.hidden = false;
    this.title.textContent = `${job.name || job.id}`;
    this.el.dataset.job = job.id;
    const s = job.settings || {};
    this.canvas.width = s.width || 1;
    this.canvas.height = s.height || 1;
    this.ctx.fillStyle = '#000';
    this.ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    this.gen += 1;
    this.tileWorker.postMessage({ type: 'reset', gen: this.gen, width: this.canvas.width, height: this.canvas.height });
    this.tileVersion = 0;
    this.wantVersion = 0;
    this.framePasses = [];
    this.frameCount = 0;
    if (Number.isFinite(s.exposure)) this.exposure.value = String(s.exposure);
    if (s.toneCurve === 'aces' || s.toneCurve === 'clamp') this.curve.value = s.toneCurve;
    this.exposureOut.textContent = `${Number(this.exposure.value).toFixed(1)} EV`;
    this.canvas.dataset.tileVersion = '0';
    this.canvas.dataset.frames = '0';
    this.comparePass.replaceChildren();
    this.comparePass.hidden = true;
    this.compare.checked = false;
    this.points = [];
    this.base = { elapsed: job.elapsedSeconds || 0, passes: job.passes || 0, at: performance.now() };
    this.origin = { ...this.base };
    this.resetView();
    this.renderStats();
    drawErrorPlot(this.plot, this.points);
    this.draw();            // the tone table for this job's exposure and curve
    this.fetchTiles(true);  // a job already under way: everything so far in one request
    this.stream = new JobEvents(`/api/v1/jobs/${job.id}/events`, {
      headers: () => authHeaders(),
      onEvent: (type, data, id) => this.onEvent(type, data, id),
      onState: (state, detail) => this.onConnection(state, detail),
    }).start();
  }

  stop() {
    if (this.stream) this.stream.stop();
    this.stream = null;
  }

  onConnection(state, detail) {
    const text = {
      connecting: 'connecting…',
      open: 'live',
      reconnecting: `reconnecting…${detail ? ` (${detail})` : ''}`,
      closed: 'finished: stream closed',
      error: `error: ${detail}`,
    }[state];
    this.conn.textContent = text;
    this.conn.dataset.state = state;
    if (state === 'error') this.onError(`Event stream: ${detail}`);
    if (state === 'open' && this.job) this.fetchTiles(true);  // tiles missed while away
  }

  onEvent(type, data, id) {
    if (!this.job) return;
    // For whoever listens (the end-to-end test checks that no event is lost).
    this.el.dispatchEvent(new CustomEvent('job-event', { detail: { id, type, job: this.job.id } }));
    if (type === 'progress') {
      this.job.passes = data.passes;
      if (data.passesTotal) this.job.passesTotal = data.passesTotal;
      if (data.errorEstimate !== null && data.errorEstimate !== undefined) {
        this.job.errorEstimate = data.errorEstimate;
        // Events from before this view opened: their time is interpolated.
        const t =
          data.passes <= this.origin.passes && this.origin.passes > 0
            ? (this.origin.elapsed * data.passes) / this.origin.passes
            : this.elapsed();
        this.points.push({ t, e: data.errorEstimate, passes: data.passes });
        drawErrorPlot(this.plot, this.points);
      }
      this.syncJob(false);
    } else if (type === 'tiles') {
      this.job.passes = Math.max(this.job.passes || 0, data.pass || 0);
      this.wantVersion = Math.max(this.wantVersion, data.version || 0);
      if (this.wantVersion > this.tileVersion) this.fetchTiles(false);
    } else if (type === 'state') {
      this.job.state = data.state;
      this.syncJob(true);
    }
    this.renderStats();
  }

  // Re-reads the job (worker, elapsed time, links), at most once a second unless forced.
  async syncJob(force) {
    const now = performance.now();
    if (!force && this.lastSync && now - this.lastSync < 1000) return;
    this.lastSync = now;
    const id = this.job.id;
    try {
      const job = await api.job(id);
      if (!this.job || this.job.id !== id) return;
      this.job = { ...job, passes: Math.max(job.passes, this.job.passes || 0) };
      this.base = { elapsed: job.elapsedSeconds, passes: job.passes, at: performance.now() };
      this.renderStats();
      this.onJobChanged(job);
    } catch (e) {
      this.onError(`Job ${id}: ${describeError(e)}`);
    }
  }

  elapsed() {
    if (!this.job) return 0;
    const running = !TERMINAL.has(this.job.state) && this.job.state !== 'queued';
    return this.base.elapsed + (running ? (performance.now() - this.base.at) / 1000 : 0);
  }

  renderStats() {
    const j = this.job;
    if (!j) return;
    const total = j.passesTotal || (j.settings && j.settings.passes) || 0;
    const passes = j.passes || 0;
    this.progress.max = Math.max(total, 1);
    this.progress.value = passes;
    const elapsed = this.elapsed();
    let eta = NaN;
    if (TERMINAL.has(j.state)) eta = 0;
    else if (passes > 0 && total > passes) eta = (elapsed / passes) * (total - passes);
    const limit = j.settings && j.settings.timeLimit;
    if (limit > 0 && !TERMINAL.has(j.state)) eta = Math.min(Number.isFinite(eta) ? eta : Infinity, limit - elapsed);
    const rows = {
      state: j.state,
      passes: `${passes} / ${total}`,
      spp: String(j.samplesPerPixel !== undefined ? Math.max(j.samplesPerPixel, passes) : passes),
      photons: j.photonsPerPass === null || j.photonsPerPass === undefined
        ? 'auto (grows with the passes)'
        : (passes * j.photonsPerPass).toLocaleString('en-US'),
      elapsed: formatSeconds(elapsed),
      eta: TERMINAL.has(j.state) ? '–' : formatSeconds(eta),
      error: j.errorEstimate ? j.errorEstimate.toExponential(2) : '–',
      worker: j.worker || '–',
    };
    for (const [k, v] of Object.entries(rows)) {
      const dd = this.stats.querySelector(`[data-stat="${k}"]`);
      if (dd && dd.textContent !== v) dd.textContent = v;
    }
  }

  // Fetches every tile newer than the version drawn, one request at a time; an event
  // that announces a newer version while one is in flight is picked up after it.
  async fetchTiles(always) {
    if (this.fetchingGen === this.gen) {
      if (always) this.wantVersion = Math.max(this.wantVersion, this.tileVersion + 1);
      return;
    }
    const id = this.job.id;
    const gen = this.gen;
    this.fetchingGen = gen;
    try {
      while (always || this.wantVersion > this.tileVersion) {
        always = false;
        const buffer = await api.tiles(id, this.tileVersion);
        if (gen !== this.gen) return;
        const version = buffer.byteLength >= 32 ? new DataView(buffer).getUint32(24, true) : 0;
        if (version <= this.tileVersion) break;
        this.tileVersion = version;
        this.tileWorker.postMessage({ type: 'tiles', gen, buffer }, [buffer]);
      }
    } catch (e) {
      if (gen === this.gen) this.onError(`Tiles of ${id}: ${describeError(e)}`);
    } finally {
      if (this.fetchingGen === gen) this.fetchingGen = 0;
    }
  }

  onTileWorker(m) {
    if (m.gen !== this.gen) return;
    if (m.type === 'error') {
      this.onError(`Tiles of ${this.job ? this.job.id : '?'}: ${m.message}`);
    } else if (m.type === 'tiles') {
      for (const r of m.rects) this.ctx.putImageData(new ImageData(r.rgba, r.w, r.h), r.x, r.y);
      if (!m.count) return;
      this.framePasses = m.frames;
      this.updateCompareChoices();
      this.frameCount += 1;
      this.canvas.dataset.tileVersion = String(m.version);
      this.canvas.dataset.passes = String(m.pass);
      this.canvas.dataset.frames = String(this.frameCount);
    } else if (m.type === 'full') {
      this.ctx.putImageData(new ImageData(m.rgba, this.canvas.width, this.canvas.height), 0, 0);
      this.canvas.dataset.showing = m.show >= 0 ? `pass ${m.pass}` : 'current';
      this.canvas.dataset.repainted = String(m.request);  // the request on the canvas
    }
  }

  // Earlier frames: all but the newest, which is what the canvas shows live.
  updateCompareChoices() {
    const earlier = this.framePasses.slice(0, -1);
    const selected = this.comparePass.value;
    this.comparePass.replaceChildren(...earlier.map((p, i) => new Option(`pass ${p} (frame ${i + 1})`, String(i))));
    if (selected && Number(selected) < earlier.length) this.comparePass.value = selected;
    this.compare.disabled = earlier.length < 1;
    this.comparePass.hidden = earlier.length < 1;
  }

  // Repaints the whole canvas from the tile worker's memory with the current exposure,
  // tone curve and compare choice: no request.
  draw() {
    const show = this.compare.checked && this.framePasses.length > 1 ? Number(this.comparePass.value) || 0 : -1;
    // Numbered, so that the newest repaint can be told from older ones still in flight
    // (data-requested and data-repainted on the canvas).
    const request = (Number(this.canvas.dataset.requested) || 0) + 1;
    this.canvas.dataset.requested = String(request);
    this.tileWorker.postMessage({
      type: 'tone', gen: this.gen, stops: Number(this.exposure.value), curve: this.curve.value, show, request,
    });
  }
}

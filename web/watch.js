// The watch view of one job: its events (events.js), the preview drawn at the image's
// real size with zoom and pan, exposure and tone curve applied here in the browser,
// progress with passes / samples per pixel / photons / elapsed / ETA, the error plot,
// and a toggle that shows an earlier pass instead of the current one.
import { api, authHeaders, describeError } from './api.js';
import { JobEvents } from './events.js';
import { drawErrorPlot } from './plot.js';

const TERMINAL = new Set(['done', 'failed', 'cancelled']);
const KEEP_FRAMES = 12;

// sRGB byte → sRGB byte after `stops` of exposure and a tone curve, on linear light.
function buildLut(stops, curve) {
  const lut = new Uint8ClampedArray(256);
  const gain = 2 ** stops;
  for (let i = 0; i < 256; ++i) {
    const c = i / 255;
    let v = (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4) * gain;
    if (curve === 'filmic') v = (v * (2.51 * v + 0.03)) / (v * (2.43 * v + 0.59) + 0.14);  // ACES fit
    v = Math.min(Math.max(v, 0), 1);
    lut[i] = Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * v ** (1 / 2.4) - 0.055));
  }
  return lut;
}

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
    this.frames = [];  // [{passes, bitmap}], oldest first
    this.current = null;
    this.frameCount = 0;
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
    for (const f of this.frames) f.bitmap.close();
    this.frames = [];
    this.current = null;
    this.frameCount = 0;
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
    this.fetching = false;
    this.pending = false;
    if (job.links && job.links.preview) this.refreshPreview();
    this.stream = new JobEvents(`/api/v1/jobs/${job.id}/events`, {
      headers: () => authHeaders(),
      onEvent: (type, data) => this.onEvent(type, data),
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
  }

  onEvent(type, data) {
    if (!this.job) return;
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
    } else if (type === 'tile') {
      this.job.passes = Math.max(this.job.passes || 0, data.passes || 0);
      this.refreshPreview();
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
    const photons = passes * (j.photonsPerPass || 0);
    const rows = {
      state: j.state,
      passes: `${passes} / ${total}`,
      spp: String(j.samplesPerPixel !== undefined ? Math.max(j.samplesPerPixel, passes) : passes),
      photons: photons.toLocaleString('en-US'),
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

  // Fetches preview.png (decoded off the main thread by createImageBitmap); a tile
  // event that comes while one is in flight asks for one more fetch after it.
  async refreshPreview() {
    if (this.fetching) {
      this.pending = true;
      return;
    }
    this.fetching = true;
    const id = this.job.id;
    try {
      do {
        this.pending = false;
        const blob = await api.file(id, 'preview.png');
        const bitmap = await createImageBitmap(blob);
        if (!this.job || this.job.id !== id) {
          bitmap.close();
          return;
        }
        this.addFrame(bitmap);
      } while (this.pending);
    } catch (e) {
      this.onError(`Preview of ${id}: ${describeError(e)}`);
    } finally {
      this.fetching = false;
    }
  }

  addFrame(bitmap) {
    const passes = this.job.passes || 0;
    if (bitmap.width !== this.canvas.width || bitmap.height !== this.canvas.height) {
      this.canvas.width = bitmap.width;
      this.canvas.height = bitmap.height;
      this.resetView();
    }
    const frame = { passes, bitmap };
    this.current = frame;
    this.frames.push(frame);
    if (this.frames.length > KEEP_FRAMES) {
      // Keep the first frame (the noisiest) and the latest ones.
      const [old] = this.frames.splice(1, 1);
      old.bitmap.close();
    }
    const selected = this.comparePass.value;
    this.comparePass.replaceChildren(
      ...this.frames.slice(0, -1).map((f, i) => new Option(`pass ${f.passes} (frame ${i + 1})`, String(i))),
    );
    if (selected && Number(selected) < this.frames.length - 1) this.comparePass.value = selected;
    this.compare.disabled = this.frames.length < 2;
    this.comparePass.hidden = this.frames.length < 2;
    this.frameCount += 1;
    this.draw();
    this.canvas.dataset.frames = String(this.frameCount);
    this.canvas.dataset.passes = String(passes);
  }

  draw() {
    let frame = this.current;
    if (this.compare.checked && this.frames.length > 1) {
      frame = this.frames[Number(this.comparePass.value) || 0] || frame;
    }
    if (!frame) return;
    this.canvas.dataset.showing = frame === this.current ? 'current' : `pass ${frame.passes}`;
    const stops = Number(this.exposure.value);
    const curve = this.curve.value;
    this.ctx.drawImage(frame.bitmap, 0, 0);
    if (stops === 0 && curve === 'none') return;
    const image = this.ctx.getImageData(0, 0, this.canvas.width, this.canvas.height);
    const lut = buildLut(stops, curve);
    const d = image.data;
    for (let i = 0; i < d.length; i += 4) {
      d[i] = lut[d[i]];
      d[i + 1] = lut[d[i + 1]];
      d[i + 2] = lut[d[i + 2]];
    }
    this.ctx.putImageData(image, 0, 0);
  }
}

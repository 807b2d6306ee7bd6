// The interactive preview (issue 15): an interactive job on the uploaded scene, steered
// by OrbitControls (orbit_controls.js) and shown frame by frame.
//   open → POST /api/v1/jobs {interactive: true} → wait for a worker's view (job.view:
//   its camera and the scene's bounds, the orbit's start) → long-poll GET .../frame
//   and draw each frame whole → every move PUT .../camera, one request in flight, the
//   newest camera sent when it returns (the server coalesces too).
// A frame is a TileSet of every tile; its view field is the camera version it was
// rendered at, and a frame older than the newest view drawn is dropped, so two views
// never mix. Pixels: linear half floats through a table to sRGB with a clamp (the
// formula of shaders/render/tonemap.comp at 0 EV, as tile_worker.js builds it).
'use strict';

import { api, authHeaders, ApiError, describeError } from './api.js';
import { OrbitControls } from './orbit_controls.js';

function halfToFloat(h) {
  const e = (h >> 10) & 0x1f;
  const m = h & 0x3ff;
  const s = h & 0x8000 ? -1 : 1;
  if (e === 0) return s * m * 2 ** -24;
  if (e === 31) return m ? NaN : s * Infinity;
  return s * (1024 + m) * 2 ** (e - 25);
}

function srgbTable() {
  const table = new Uint8Array(65536);
  for (let h = 0; h < 65536; ++h) {
    let c = halfToFloat(h);
    c = Number.isNaN(c) ? 0 : Math.min(Math.max(c, 0), 1);
    c = c > 0.0031308 ? 1.055 * c ** (1 / 2.4) - 0.055 : 12.92 * c;
    table[h] = Math.round(c * 255);
  }
  return table;
}

// The TileSet's header and every tile drawn into rgba (width * height * 4).
export function decodeFrame(buffer, rgba, table) {
  const v = new DataView(buffer);
  const u32 = (at) => v.getUint32(at, true);
  const head = { width: u32(4), height: u32(8), tileSize: u32(12), pass: u32(16), count: u32(20), number: u32(24), view: u32(28) };
  const halfs = new Uint16Array(buffer);
  let at = 32;
  for (let i = 0; i < head.count; ++i) {
    const tx = u32(at), ty = u32(at + 4), w = u32(at + 8), h = u32(at + 12);
    at += 16;
    let k = at / 2;
    for (let y = 0; y < h; ++y) {
      let o = ((ty * head.tileSize + y) * head.width + tx * head.tileSize) * 4;
      for (let x = 0; x < w; ++x, o += 4, k += 3) {
        rgba[o] = table[halfs[k]];
        rgba[o + 1] = table[halfs[k + 1]];
        rgba[o + 2] = table[halfs[k + 2]];
        rgba[o + 3] = 255;
      }
    }
    at += (w * h * 6 + 3) & ~3;
  }
  return head;
}

async function call(method, path, body, as = 'json') {
  const res = await fetch(path, {
    method,
    headers: authHeaders(body !== undefined ? { 'Content-Type': 'application/json' } : {}),
    body: body !== undefined ? JSON.stringify(body) : undefined,
    cache: 'no-store',
  });
  if (!res.ok) {
    let j = null;
    try { j = await res.json(); } catch { /* not JSON */ }
    const e = j && j.error ? j.error : { code: `http_${res.status}`, message: res.statusText };
    throw new ApiError(res.status, e.code, e.message, e.details);
  }
  if (res.status === 204) return null;
  return as === 'arrayBuffer' ? res.arrayBuffer() : res.json();
}

export class InteractiveView {
  // root: the section; its elements are found by id.
  constructor(root, { onError = () => {}, onRenderJob = () => {} } = {}) {
    this.root = root;
    this.canvas = root.querySelector('#live-canvas');
    this.state = root.querySelector('#live-state');
    this.onError = onError;
    this.onRenderJob = onRenderJob;
    this.table = srgbTable();
    this.job = null;
    this.settings = null;
    this.version = 0;       // the newest camera version the server acknowledged
    this.drawnView = -1;    // the view of the frame on the canvas
    this.frameNumber = 0;
    this.sending = false;
    this.dirty = false;
    this.closed = true;
    this.log = [];          // [{view, pass, at}] per frame drawn (tests read it)
    this.controls = new OrbitControls(this.canvas, {
      onChange: () => this.cameraChanged(),
      onPick: (x, y) => this.pick(x, y),
    });
    root.querySelector('#live-render').addEventListener('click', () => this.renderThisView());
    root.querySelector('#live-copy').addEventListener('click', () => this.copyCamera());
    root.querySelector('#live-end').addEventListener('click', () => this.close());
    // Leaving the page ends the job at once instead of at the idle timeout.
    addEventListener('pagehide', () => this.close(true));
  }

  async open(sceneId, settings) {
    await this.close();
    this.root.hidden = false;
    this.settings = { ...settings };
    this.canvas.width = settings.width;
    this.canvas.height = settings.height;
    this.ctx = this.canvas.getContext('2d');
    this.image = this.ctx.createImageData(settings.width, settings.height);
    this.closed = false;
    this.version = 0;
    this.drawnView = -1;
    this.frameNumber = 0;
    this.log = [];
    this.say('opening an interactive job…');
    this.job = await api.createJob({ scene: sceneId, settings, interactive: true, name: 'interactive preview' });
    this.say(`${this.job.id}: waiting for a worker…`);
    this.streamFrames();
    for (;;) {
      if (this.closed) return;
      const job = await call('GET', `/api/v1/jobs/${this.job.id}`);
      if (job.view) {
        this.controls.fromCamera(job.view.cameraTransform, job.view.boundsMin, job.view.boundsMax, job.view.yfov);
        break;
      }
      if (['failed', 'cancelled', 'done'].includes(job.state)) throw new Error(`the interactive job is ${job.state}`);
      await new Promise((r) => setTimeout(r, 200));
    }
    this.say(`${this.job.id}: drag to orbit, right-drag to pan, wheel to dolly, alt-wheel to zoom, double-click to set the target`);
    this.canvas.focus();
  }

  say(text) {
    if (this.state) this.state.textContent = text;
  }

  async streamFrames() {
    const id = this.job.id;
    while (!this.closed && this.job && this.job.id === id) {
      let buffer;
      try {
        buffer = await call('GET', `/api/v1/jobs/${id}/frame?after=${this.frameNumber}&wait=10`, undefined, 'arrayBuffer');
      } catch (e) {
        if (this.closed) return;
        if (e.status === 409 || e.status === 404) {
          this.say(`${id}: ended (${e.message})`);
          this.closed = true;
          return;
        }
        await new Promise((r) => setTimeout(r, 500));
        continue;
      }
      if (!buffer) continue;
      const view = new DataView(buffer);
      const number = view.getUint32(24, true), frameView = view.getUint32(28, true);
      this.frameNumber = number;
      if (frameView < this.drawnView) continue;  // an older view than the one shown: never mix
      const head = decodeFrame(buffer, this.image.data, this.table);
      this.ctx.putImageData(this.image, 0, 0);
      this.drawnView = head.view;
      this.log.push({ view: head.view, pass: head.pass, at: performance.now() });
      if (this.log.length > 1000) this.log.splice(0, 500);
    }
  }

  cameraChanged() {
    if (!this.job || this.closed) return;
    this.dirty = true;
    if (!this.sending) this.sendCamera();
  }

  // One PUT in flight; moves made meanwhile are sent as one, the newest, when it returns.
  async sendCamera() {
    this.sending = true;
    try {
      while (this.dirty && !this.closed) {
        this.dirty = false;
        const body = { cameraTransform: this.controls.matrix(), yfov: this.controls.yfov };
        const reply = await call('PUT', `/api/v1/jobs/${this.job.id}/camera`, body);
        this.version = reply.version;
      }
    } catch (e) {
      if (!this.closed) this.onError(`Camera: ${describeError(e)}`);
    } finally {
      this.sending = false;
    }
  }

  async pick(x, y) {
    if (!this.job || this.closed) return;
    try {
      const r = await call('POST', `/api/v1/jobs/${this.job.id}/pick`, { x, y });
      if (r.hit) this.controls.setTarget(r.hit);
      else this.say('nothing under the cursor: the target stays');
    } catch (e) {
      this.onError(`Pick: ${describeError(e)}`);
    }
  }

  // The view as render settings (a batch job's, or copied): the pose and the field of
  // view the zoom left it at.
  cameraJson() {
    return {
      cameraTransform: this.controls.matrix().map((v) => Math.round(v * 1e9) / 1e9),
      yfov: Math.round(this.controls.yfov * 1e9) / 1e9,
    };
  }

  async copyCamera() {
    const text = JSON.stringify(this.cameraJson());
    this.root.querySelector('#live-json').value = text;
    try {
      await navigator.clipboard.writeText(text);
      this.say('camera copied as JSON');
    } catch {
      this.say('camera JSON below (the clipboard is not available here)');
    }
  }

  async renderThisView() {
    if (!this.job) return;
    try {
      const settings = { ...this.settings, ...this.cameraJson() };
      const job = await api.createJob({ scene: this.job.scene, settings, name: 'view from the interactive preview' });
      this.say(`queued ${job.id}`);
      this.onRenderJob(job);
    } catch (e) {
      this.onError(`Render this view: ${describeError(e)}`);
    }
  }

  async close(leaving = false) {
    const job = this.job;
    this.closed = true;
    if (!job) return;
    this.job = null;
    const path = `/api/v1/jobs/${encodeURIComponent(job.id)}/cancel`;
    if (leaving) {
      fetch(path, { method: 'POST', headers: authHeaders(), keepalive: true }).catch(() => {});
      return;
    }
    try {
      await call('POST', path);
    } catch {
      // already ended (idle, or cancelled elsewhere)
    }
    this.say(`${job.id}: ended`);
  }
}

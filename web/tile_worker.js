// The canvas's pixels, off the main thread (a Web Worker started by tile_view.js).
// It keeps the job's image as the half floats the server sends (api/openapi.yaml:
// TileSet; linear RGB radiance), copies of it at earlier passes for the compare
// toggle, and a 65 536-entry table from half bits to an 8-bit sRGB value for the
// current exposure and tone curve — the formula of shaders/render/tonemap.comp, the
// worker's PNG tone mapping: c * 2^exposure, then ACES (Narkowicz 2015) or a clamp,
// then the sRGB transfer function, rounded. Moving the exposure slider rebuilds the
// table and repaints from memory: no request.
//
// Every message carries the view's generation `gen` (one per watched job), echoed back.
// Messages in:  {type: 'reset', width, height}
//               {type: 'tiles', buffer}                  (an ArrayBuffer, transferred)
//               {type: 'tone', stops, curve, show, request} (show: -1 current, else a frame)
// Messages out: {type: 'tiles', version, pass, count, frames, rects: [{x, y, w, h, rgba}]}
//               {type: 'full', show, request, rgba}  {type: 'error', message}
'use strict';

const MEMORY_FOR_FRAMES = 256 * 1024 * 1024;
const KEEP_FRAMES = 12;

let width = 0;
let height = 0;
let image = new Uint16Array(0);
let frames = [];  // [{pass, halfs}], oldest first; the last is the newest state
let version = 0;
let show = -1;
let lut = null;

function halfToFloat(h) {
  const e = (h >> 10) & 0x1f;
  const m = h & 0x3ff;
  const s = h & 0x8000 ? -1 : 1;
  if (e === 0) return s * m * 2 ** -24;
  if (e === 31) return m ? NaN : s * Infinity;
  return s * (1024 + m) * 2 ** (e - 25);
}

function aces(x) {
  return Math.min(Math.max((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0), 1);
}

function encodeSrgb(c) {
  c = Math.min(Math.max(c, 0), 1);
  return c > 0.0031308 ? 1.055 * c ** (1 / 2.4) - 0.055 : 12.92 * c;
}

function buildLut(stops, curve) {
  const table = new Uint8Array(65536);
  const gain = 2 ** stops;
  for (let h = 0; h < 65536; ++h) {
    let c = halfToFloat(h) * gain;
    if (Number.isNaN(c)) c = 0;
    if (curve === 'aces') c = aces(c);
    table[h] = Math.round(encodeSrgb(c) * 255);
  }
  return table;
}

// RGBA of the rectangle (x, y, w, h) of a half image.
function paint(halfs, x, y, w, h) {
  const rgba = new Uint8ClampedArray(w * h * 4);
  for (let j = 0; j < h; ++j) {
    let src = ((y + j) * width + x) * 3;
    let dst = j * w * 4;
    for (let i = 0; i < w; ++i, src += 3, dst += 4) {
      rgba[dst] = lut[halfs[src]];
      rgba[dst + 1] = lut[halfs[src + 1]];
      rgba[dst + 2] = lut[halfs[src + 2]];
      rgba[dst + 3] = 255;
    }
  }
  return rgba;
}

function keepFrame(pass) {
  const last = frames[frames.length - 1];
  if (last && last.pass === pass) {
    last.halfs.set(image);
    return;
  }
  const limit = Math.max(2, Math.min(KEEP_FRAMES, Math.floor(MEMORY_FOR_FRAMES / Math.max(image.byteLength, 1))));
  frames.push({ pass, halfs: image.slice() });
  // Keep the first frame (the noisiest) and the latest ones.
  while (frames.length > limit) frames.splice(1, 1);
}

function applyTiles(buffer) {
  const view = new DataView(buffer);
  const u32 = (at) => view.getUint32(at, true);
  if (buffer.byteLength < 32 || u32(0) !== 0x31544650) throw new Error('not a tile set (PFT1)');
  if (u32(4) !== width || u32(8) !== height) throw new Error(`tile set of ${u32(4)}x${u32(8)}, image ${width}x${height}`);
  const tileSize = u32(12);
  const pass = u32(16);
  const count = u32(20);
  const rects = [];
  let at = 32;
  for (let n = 0; n < count; ++n) {
    if (at + 16 > buffer.byteLength) throw new Error('tile set cut short');
    const tx = u32(at);
    const ty = u32(at + 4);
    const w = u32(at + 8);
    const h = u32(at + 12);
    at += 16;
    const x = tx * tileSize;
    const y = ty * tileSize;
    if (x + w > width || y + h > height || at + w * h * 6 > buffer.byteLength) throw new Error('tile outside the image');
    const halfs = new Uint16Array(buffer, at, w * h * 3);  // `at` stays 4-aligned
    for (let j = 0; j < h; ++j) image.set(halfs.subarray(j * w * 3, (j + 1) * w * 3), ((y + j) * width + x) * 3);
    at += (w * h * 6 + 3) & ~3;
    rects.push({ x, y, w, h });
  }
  if (count > 0) keepFrame(pass);
  version = Math.max(version, u32(24));
  if (show >= 0) return { version, pass, count, rects: [] };
  for (const r of rects) r.rgba = paint(image, r.x, r.y, r.w, r.h);
  return { version, pass, count, rects };
}

self.onmessage = (e) => {
  const m = e.data;
  try {
    if (m.type === 'reset') {
      width = m.width;
      height = m.height;
      image = new Uint16Array(width * height * 3);
      frames = [];
      version = 0;
      show = -1;
      if (!lut) lut = buildLut(0, 'clamp');
    } else if (m.type === 'tiles') {
      const out = applyTiles(m.buffer);
      out.frames = frames.map((f) => f.pass);
      self.postMessage({ type: 'tiles', gen: m.gen, ...out }, out.rects.map((r) => r.rgba.buffer));
    } else if (m.type === 'tone') {
      lut = buildLut(m.stops, m.curve);
      // Earlier frames are all but the newest, which is the current image.
      show = m.show >= 0 && m.show < frames.length - 1 ? m.show : -1;
      const rgba = paint(show >= 0 ? frames[show].halfs : image, 0, 0, width, height);
      const pass = show >= 0 ? frames[show].pass : null;
      // request: which of the page's repaint requests this is, so it can tell the
      // newest from one still in flight.
      self.postMessage({ type: 'full', gen: m.gen, show, pass, request: m.request, rgba }, [rgba.buffer]);
    }
  } catch (err) {
    self.postMessage({ type: 'error', gen: m.gen, message: String(err && err.message ? err.message : err) });
  }
};

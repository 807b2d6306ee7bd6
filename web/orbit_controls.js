// Orbit controls for the interactive preview (issue 15), with the conventions of glTF
// viewers (three.js OrbitControls, the Khronos sample viewer): the camera orbits a
// target at a distance, +y up.
//   mouse:    drag orbits; right-drag, or shift/ctrl/meta-drag, pans; the wheel dollies
//             (distance to the target); alt-wheel zooms (field of view)
//   touch:    one finger orbits; two fingers pinch to dolly and move to pan
//   keyboard: arrows pan, shift-arrows orbit, + and - dolly, [ and ] zoom
//   double-click: the owner sets the target to the surface under the cursor (setTarget)
// The state is target, distance, azimuth theta (about +y, from +z), polar phi (from +y)
// and the vertical field of view; matrix() is the camera-to-world pose, column-major
// like a glTF node matrix (the API's cameraTransform).
'use strict';

const EPS = 1e-4;

function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function norm(a) { const l = Math.hypot(a[0], a[1], a[2]) || 1; return scale(a, 1 / l); }

export class OrbitControls {
  // element: the canvas; onChange() after every move; onPick(x, y) on double-click, with
  // the pixel in the element's own pixels (canvas width/height).
  constructor(element, { onChange = () => {}, onPick = () => {} } = {}) {
    this.element = element;
    this.onChange = onChange;
    this.onPick = onPick;
    this.target = [0, 0, 0];
    this.distance = 1;
    this.theta = 0;
    this.phi = Math.PI / 2;
    this.yfov = 0.8;
    this.pointers = new Map();  // pointerId → {x, y}
    this.mode = null;           // 'orbit' | 'pan' | 'touch'
    this.pinch = null;          // two-finger gesture: {distance, mid}
    this.attach();
  }

  // From a camera pose (16 numbers, column-major) and the scene's bounds: the target
  // is the point on the view axis nearest the bounds' centre.
  fromCamera(matrix, boundsMin, boundsMax, yfov) {
    const pos = [matrix[12], matrix[13], matrix[14]];
    const back = norm([matrix[8], matrix[9], matrix[10]]);  // the camera looks down -z
    const center = scale(add(boundsMin, boundsMax), 0.5);
    const size = Math.hypot(...sub(boundsMax, boundsMin)) || 1;
    const along = Math.max(dot(sub(center, pos), scale(back, -1)), 0.05 * size);
    this.target = add(pos, scale(back, -along));
    this.yfov = yfov;
    this.lookFrom(pos);
  }

  // Keeps the camera where it is, looking at the new target.
  setTarget(point) {
    const pos = this.position();
    this.target = point.slice();
    this.lookFrom(pos);
    this.onChange();
  }

  lookFrom(pos) {
    const offset = sub(pos, this.target);
    this.distance = Math.max(Math.hypot(...offset), EPS);
    this.theta = Math.atan2(offset[0], offset[2]);
    this.phi = Math.acos(Math.min(Math.max(offset[1] / this.distance, -1), 1));
    this.clamp();
  }

  clamp() {
    this.phi = Math.min(Math.max(this.phi, EPS), Math.PI - EPS);
    this.distance = Math.max(this.distance, EPS);
    this.yfov = Math.min(Math.max(this.yfov, 0.02), 2.8);
  }

  position() {
    const s = Math.sin(this.phi);
    return add(this.target, scale([s * Math.sin(this.theta), Math.cos(this.phi), s * Math.cos(this.theta)], this.distance));
  }

  // Camera-to-world, column-major: right, up, back, position.
  matrix() {
    const pos = this.position();
    const z = norm(sub(pos, this.target));
    const x = norm(cross([0, 1, 0], z));
    const y = cross(z, x);
    return [x[0], x[1], x[2], 0, y[0], y[1], y[2], 0, z[0], z[1], z[2], 0, pos[0], pos[1], pos[2], 1];
  }

  // Drags of dx, dy CSS pixels; a full height turns the view 2 pi (three.js's rate).
  orbit(dx, dy) {
    const h = this.element.clientHeight || 1;
    this.theta -= (2 * Math.PI * dx) / h;
    this.phi -= (2 * Math.PI * dy) / h;
    this.clamp();
    this.onChange();
  }

  // The target moves with the cursor: one pixel is the view's height at the target over
  // the element's height.
  pan(dx, dy) {
    const h = this.element.clientHeight || 1;
    const perPixel = (2 * this.distance * Math.tan(this.yfov / 2)) / h;
    const m = this.matrix();
    const right = [m[0], m[1], m[2]], up = [m[4], m[5], m[6]];
    this.target = add(this.target, add(scale(right, -dx * perPixel), scale(up, dy * perPixel)));
    this.onChange();
  }

  dolly(factor) {
    this.distance *= factor;
    this.clamp();
    this.onChange();
  }

  zoom(factor) {
    this.yfov *= factor;
    this.clamp();
    this.onChange();
  }

  attach() {
    const el = this.element;
    el.style.touchAction = 'none';
    el.addEventListener('contextmenu', (e) => e.preventDefault());
    el.addEventListener('pointerdown', (e) => {
      el.setPointerCapture(e.pointerId);
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (e.pointerType === 'touch') {
        this.mode = 'touch';
        this.pinch = this.pointers.size === 2 ? this.twoFingers() : null;
      } else {
        this.mode = e.button === 2 || e.shiftKey || e.ctrlKey || e.metaKey ? 'pan' : 'orbit';
      }
    });
    el.addEventListener('pointermove', (e) => {
      const last = this.pointers.get(e.pointerId);
      if (!last) return;
      const dx = e.clientX - last.x, dy = e.clientY - last.y;
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.mode === 'touch' && this.pointers.size === 2) {
        const now = this.twoFingers();
        if (this.pinch) {
          if (now.distance > 0) this.distance *= this.pinch.distance / now.distance;
          this.pan(now.mid[0] - this.pinch.mid[0], now.mid[1] - this.pinch.mid[1]);
        }
        this.pinch = now;
      } else if (this.mode === 'pan') {
        this.pan(dx, dy);
      } else if (this.mode) {
        this.orbit(dx, dy);
      }
    });
    const end = (e) => {
      this.pointers.delete(e.pointerId);
      this.pinch = this.pointers.size === 2 ? this.twoFingers() : null;
      if (this.pointers.size === 0) this.mode = null;
    };
    el.addEventListener('pointerup', end);
    el.addEventListener('pointercancel', end);
    el.addEventListener('wheel', (e) => {
      e.preventDefault();
      const factor = Math.pow(0.95, -Math.sign(e.deltaY) * Math.min(Math.abs(e.deltaY) / 50, 4));
      if (e.altKey) this.zoom(factor);
      else this.dolly(factor);
    }, { passive: false });
    el.addEventListener('dblclick', (e) => {
      const r = el.getBoundingClientRect();
      this.onPick(((e.clientX - r.left) * el.width) / r.width, ((e.clientY - r.top) * el.height) / r.height);
    });
    el.addEventListener('keydown', (e) => {
      const step = 7;  // pixels per key press, three.js's keyPanSpeed
      const keys = {
        ArrowLeft: () => (e.shiftKey ? this.orbit(-step, 0) : this.pan(step, 0)),
        ArrowRight: () => (e.shiftKey ? this.orbit(step, 0) : this.pan(-step, 0)),
        ArrowUp: () => (e.shiftKey ? this.orbit(0, -step) : this.pan(0, step)),
        ArrowDown: () => (e.shiftKey ? this.orbit(0, step) : this.pan(0, -step)),
        '+': () => this.dolly(0.9), '=': () => this.dolly(0.9), '-': () => this.dolly(1 / 0.9),
        '[': () => this.zoom(1 / 0.9), ']': () => this.zoom(0.9),
      };
      if (keys[e.key]) {
        e.preventDefault();
        keys[e.key]();
      }
    });
  }

  twoFingers() {
    const [a, b] = [...this.pointers.values()];
    return { distance: Math.hypot(a.x - b.x, a.y - b.y), mid: [(a.x + b.x) / 2, (a.y + b.y) / 2] };
  }
}

// Scene upload: a drop zone and a file picker for one .glb, or a .gltf whose buffers
// and images are data: URIs (what POST /api/v1/scenes accepts), then what the server
// found in it.
import { api, describeError } from './api.js';

export function setupUpload({ zone, input, summary, onScene, onError }) {
  async function send(files) {
    const list = [...files];
    const file = list.find((f) => /\.(glb|gltf)$/i.test(f.name));
    if (!file) {
      onError(`Choose a .glb or .gltf file (got ${list.map((f) => f.name).join(', ') || 'nothing'})`);
      return;
    }
    if (list.length > 1 && /\.gltf$/i.test(file.name))
      onError('Only the .gltf itself is uploaded: its buffers and images must be embedded as data: URIs');
    summary.textContent = `Uploading ${file.name} (${formatBytes(file.size)})…`;
    zone.setAttribute('aria-busy', 'true');
    try {
      const scene = await api.uploadScene(file);
      showScene(summary, file.name, scene);
      onScene(scene, file.name);
    } catch (e) {
      summary.textContent = '';
      onError(`Upload of ${file.name} failed: ${describeError(e)}`);
    } finally {
      zone.removeAttribute('aria-busy');
    }
  }

  input.addEventListener('change', () => {
    if (input.files.length) send(input.files);
    input.value = '';
  });
  zone.addEventListener('dragover', (e) => {
    e.preventDefault();
    zone.classList.add('over');
  });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (e) => {
    e.preventDefault();
    zone.classList.remove('over');
    if (e.dataTransfer && e.dataTransfer.files.length) send(e.dataTransfer.files);
  });
}

export function formatBytes(n) {
  if (n < 1024) return `${n} B`;
  if (n < 1 << 20) return `${(n / 1024).toFixed(1)} KiB`;
  return `${(n / (1 << 20)).toFixed(1)} MiB`;
}

function showScene(summary, name, scene) {
  summary.replaceChildren();
  const dl = document.createElement('dl');
  dl.className = 'facts';
  const rows = [
    ['Scene', name],
    ['Format', `${scene.format}, ${formatBytes(scene.bytes)}`],
    ['Triangles', scene.triangles],
    ['Lights', scene.lights],
    ['Materials', scene.materials],
    ['Cameras', scene.cameras],
    ['Id', scene.id.slice(0, 16) + '…'],
  ];
  for (const [k, v] of rows) {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = String(v);
    dd.dataset.field = k.toLowerCase();
    dl.append(dt, dd);
  }
  summary.append(dl);
  if (scene.warnings && scene.warnings.length) {
    const ul = document.createElement('ul');
    ul.className = 'warnings';
    for (const w of scene.warnings) {
      const li = document.createElement('li');
      li.textContent = w;
      ul.append(li);
    }
    summary.append(ul);
  } else {
    const p = document.createElement('p');
    p.className = 'muted';
    p.textContent = 'No warnings.';
    summary.append(p);
  }
}

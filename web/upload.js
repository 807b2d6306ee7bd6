// Scene upload: a drop zone (files or a folder), a file picker (one .glb, or a .gltf
// with its .bin and textures) and a folder picker, then what the server found in it.
// One .glb, or one .gltf alone (data: URIs), goes as the request body; a .gltf with
// other files goes as multipart/form-data, one part named "file" per file whose
// filename is its path relative to the scene folder (the picked or dropped folder;
// webkitRelativePath without its first segment), so the server resolves the glTF's
// relative URIs among them.
import { api, describeError } from './api.js';

// [{file, path}] of a picked FileList: paths relative to the picked folder, if any.
function fromFileList(files) {
  return [...files].map((file) => {
    const rel = file.webkitRelativePath || '';
    return { file, path: rel.includes('/') ? rel.slice(rel.indexOf('/') + 1) : file.name };
  });
}

// A dropped file (FileSystemFileEntry) under `prefix`.
async function fromEntry(entry, prefix, out) {
  const file = await new Promise((resolve, reject) => entry.file(resolve, reject));
  out.push({ file, path: prefix + file.name });
}

async function fromDrop(dataTransfer) {
  const entries = [...(dataTransfer.items || [])]
    .map((item) => (item.webkitGetAsEntry ? item.webkitGetAsEntry() : null))
    .filter(Boolean);
  if (!entries.length) return fromFileList(dataTransfer.files);
  const out = [];
  for (const entry of entries) {
    if (entry.isDirectory) await walk(entry, '', out);
    else await fromEntry(entry, '', out);
  }
  return out;
}

// A dropped folder: its files with paths below it.
async function walk(dir, prefix, out) {
  const reader = dir.createReader();
  for (;;) {
    const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
    if (!batch.length) return;
    for (const child of batch) {
      if (child.isDirectory) await walk(child, `${prefix}${child.name}/`, out);
      else await fromEntry(child, prefix, out);
    }
  }
}

export function setupUpload({ zone, input, folderInput, summary, onScene, onError }) {
  async function send(parts) {
    const scenes = parts.filter((p) => /\.(glb|gltf)$/i.test(p.path));
    if (scenes.length !== 1) {
      onError(
        scenes.length
          ? `Choose one scene: found ${scenes.map((p) => p.path).join(', ')}`
          : `Choose a .glb or .gltf file (got ${parts.map((p) => p.path).join(', ') || 'nothing'})`,
      );
      return;
    }
    const main = scenes[0];
    const multipart = /\.gltf$/i.test(main.path) && parts.length > 1;
    const bytes = parts.reduce((n, p) => n + p.file.size, 0);
    const what = multipart ? `${main.path} with ${parts.length - 1} other file(s)` : main.path;
    summary.textContent = `Uploading ${what} (${formatBytes(bytes)})…`;
    zone.setAttribute('aria-busy', 'true');
    try {
      const scene = multipart ? await api.uploadSceneFiles(parts) : await api.uploadScene(main.file);
      showScene(summary, main.path, scene);
      onScene(scene, main.path);
    } catch (e) {
      summary.textContent = '';
      onError(`Upload of ${what} failed: ${describeError(e)}`);
    } finally {
      zone.removeAttribute('aria-busy');
    }
  }

  for (const picker of [input, folderInput].filter(Boolean)) {
    picker.addEventListener('change', () => {
      if (picker.files.length) send(fromFileList(picker.files));
      picker.value = '';
    });
  }
  zone.addEventListener('dragover', (e) => {
    e.preventDefault();
    zone.classList.add('over');
  });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', async (e) => {
    e.preventDefault();
    zone.classList.remove('over');
    if (!e.dataTransfer) return;
    try {
      send(await fromDrop(e.dataTransfer));
    } catch (err) {
      onError(`Reading the dropped files failed: ${describeError(err)}`);
    }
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

// The page: wires the token field, the upload, the settings form, the job list and the
// watch view together. Each concept lives in its own module.
import { api, curlCommand, describeError, setToken, token, tokenSaved } from './api.js';
import { JobList, jobBody } from './jobs.js';
import { SettingsForm } from './settings.js';
import { setupUpload } from './upload.js';
import { InteractiveView } from './interactive.js';
import { WatchView } from './watch.js';

const $ = (id) => document.getElementById(id);
let scene = null;  // {id, ...} of the uploaded scene
let form = null;

function showError(text) {
  const box = $('messages');
  const p = document.createElement('p');
  p.className = 'message';
  p.textContent = text;
  const close = document.createElement('button');
  close.type = 'button';
  close.textContent = 'Dismiss';
  close.addEventListener('click', () => p.remove());
  p.append(' ', close);
  box.append(p);
  while (box.children.length > 4) box.firstElementChild.remove();
}

function showCurl(text) {
  $('curl-box').hidden = false;
  $('curl').value = text;
  const done = () => ($('form-state').textContent = 'curl command copied');
  if (navigator.clipboard && window.isSecureContext) navigator.clipboard.writeText(text).then(done, () => {});
  $('curl').select();
}

function requestBody() {
  const r = form.values();
  if (r.errors) return r;
  const body = { scene: scene.id, settings: r.settings };
  const name = $('job-name').value.trim();
  if (name) body.name = name;
  return { body };
}

function setupToken() {
  $('token').value = token();
  const state = () =>
    ($('token-state').textContent = !tokenSaved()
      ? 'enter the client token (scripts/demo prints it), or Save it empty for a --no-auth server'
      : token()
        ? 'token saved in this browser'
        : 'no token (--no-auth server)');
  state();
  $('token-form').addEventListener('submit', (e) => {
    e.preventDefault();
    setToken($('token').value.trim());
    state();
    jobs.refresh();
    watchLinkedJob();
  });
}

const watch = new WatchView($('watch'), {
  onError: showError,
  onJobChanged: (job) => jobs.update(job),
});

const live = new InteractiveView($('live'), {
  onError: showError,
  onRenderJob: (job) => {
    jobs.update(job);
    jobs.refresh();
  },
});

const jobs = new JobList($('job-rows'), {
  onWatch: (job) => {
    watch.watch(job);
    $('viewport').focus();
  },
  onRerun: (job) => {
    scene = { id: job.scene };
    if (form) form.load(job.settings || {});
    $('job-name').value = job.name || '';
    $('scene-summary').textContent = `Re-running ${job.id} on scene ${job.scene.slice(0, 16)}…: change settings, then Render.`;
    $('render').disabled = !form;
    $('set-width').focus();
  },
  onError: showError,
  onCurl: showCurl,
});

async function setupForm() {
  try {
    const schema = await api.schema();
    form = new SettingsForm($('settings'), schema);
    $('render').disabled = !scene;
    $('explore').disabled = !scene;
  } catch (e) {
    $('settings').textContent = '';
    showError(`Settings schema: ${describeError(e)}`);
  }
}

$('job-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  if (!form || !scene) return;
  const r = requestBody();
  if (r.errors) {
    $('form-state').textContent = `Fix ${r.errors.length} setting(s): ${r.errors.join('; ')}`;
    r.first.focus();
    return;
  }
  $('render').disabled = true;
  $('form-state').textContent = 'Submitting…';
  try {
    const job = await api.createJob(r.body);
    $('form-state').textContent = `Queued ${job.id}`;
    jobs.update(job);
    watch.watch(job);
    jobs.refresh();
  } catch (err) {
    $('form-state').textContent = '';
    showError(`Render: ${describeError(err)}`);
  } finally {
    $('render').disabled = false;
  }
});

$('form-curl').addEventListener('click', () => {
  if (!form) return;
  const r = scene ? requestBody() : { body: { scene: '<upload a scene first>', settings: form.values().settings } };
  if (r.errors) showError(r.errors.join('; '));
  else showCurl(curlCommand(r.body));
});

$('jobs-refresh').addEventListener('click', () => jobs.refresh());

$('explore').addEventListener('click', async () => {
  if (!form || !scene) return;
  const r = requestBody();
  if (r.errors) {
    $('form-state').textContent = `Fix ${r.errors.length} setting(s): ${r.errors.join('; ')}`;
    return;
  }
  try {
    await live.open(scene.id, r.body.settings);
  } catch (err) {
    showError(`Interactive preview: ${describeError(err)}`);
  }
});

setupUpload({
  zone: document.body,
  input: $('scene-file'),
  folderInput: $('scene-folder'),
  summary: $('scene-summary'),
  onScene: (s) => {
    scene = s;
    $('render').disabled = !form;
    $('explore').disabled = !form;
  },
  onError: showError,
});

// A link to one job, /#job=job_0123456789abcdef (the Blender add-on's "Open in
// Browser"), opens it in the watch view once a token is saved.
async function watchLinkedJob() {
  const id = new URLSearchParams(location.hash.slice(1)).get('job');
  if (!id || !tokenSaved()) return;
  try {
    watch.watch(await api.job(id));
  } catch (err) {
    showError(`Job ${id}: ${describeError(err)}`);
  }
}

setupToken();
setupForm();
if (tokenSaved()) jobs.refresh();
else $('token').focus();
watchLinkedJob();
window.addEventListener('hashchange', watchLinkedJob);
// For tests and the console: the view's state.
window.photonfarm = { watch, jobs, jobBody, live };

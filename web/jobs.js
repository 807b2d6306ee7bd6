// The job list: state, progress, worker, time, and per job: watch, cancel, re-run with
// changed settings, download EXR and PNG, copy the equivalent curl command.
import { api, curlCommand, describeError } from './api.js';
import { Job, JobCreate, JobLinks } from './contract.js';
import { formatSeconds } from './watch.js';

const TERMINAL = new Set(['done', 'failed', 'cancelled']);

export class JobList {
  constructor(tbody, { onWatch, onRerun, onError, onCurl }) {
    this.tbody = tbody;
    this.onWatch = onWatch;
    this.onRerun = onRerun;
    this.onError = onError;
    this.onCurl = onCurl;
    this.jobs = [];
    this.timer = null;
    tbody.addEventListener('click', (e) => this.click(e));
  }

  async refresh() {
    clearTimeout(this.timer);
    try {
      const { jobs } = await api.listJobs();
      this.jobs = jobs;
      this.render();
    } catch (e) {
      this.onError(`Job list: ${describeError(e)}`);
    }
    const active = this.jobs.some((j) => !TERMINAL.has(j[Job.state]));
    this.timer = setTimeout(() => this.refresh(), active ? 1500 : 8000);
  }

  update(job) {
    const i = this.jobs.findIndex((j) => j[Job.id] === job[Job.id]);
    if (i >= 0) this.jobs[i] = job;
    else this.jobs.unshift(job);
    this.render();
  }

  render() {
    const rows = this.jobs.map((j) => this.row(j));
    if (!rows.length) {
      const tr = document.createElement('tr');
      tr.innerHTML = '<td colspan="6" class="muted">No jobs yet: upload a scene and render it.</td>';
      rows.push(tr);
    }
    // Keep the focused button focused across a re-render.
    const focused = document.activeElement;
    const key = focused && focused.dataset ? `${focused.dataset.action}:${focused.dataset.id}` : null;
    this.tbody.replaceChildren(...rows);
    if (key && this.tbody.contains(focused) === false) {
      const again = this.tbody.querySelector(
        `button[data-action="${focused.dataset.action}"][data-id="${focused.dataset.id}"]`,
      );
      if (again) again.focus();
    }
  }

  row(j) {
    const tr = document.createElement('tr');
    tr.dataset.id = j[Job.id];
    tr.dataset.state = j[Job.state];
    const cell = (text, cls) => {
      const td = document.createElement('td');
      td.textContent = text;
      if (cls) td.className = cls;
      tr.append(td);
      return td;
    };
    const name = cell(j[Job.name] || j[Job.id]);
    name.title = j[Job.id];
    const s = j[Job.settings] || {};
    const small = document.createElement('small');
    small.textContent = ` ${s.width}×${s.height}`;
    name.append(small);
    cell(j[Job.state], `state state-${j[Job.state]}`).dataset.field = 'state';
    const prog = cell('');
    const bar = document.createElement('progress');
    bar.max = Math.max(j[Job.passesTotal] || 1, 1);
    bar.value = j[Job.passes] || 0;
    bar.setAttribute('aria-label', `${j[Job.id]} progress`);
    prog.append(bar, ` ${j[Job.passes]}/${j[Job.passesTotal]}`);
    cell(j[Job.worker] || '–');
    cell(formatSeconds(j[Job.elapsedSeconds]));
    const actions = cell('', 'actions');
    const button = (action, label, aria) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.action = action;
      b.dataset.id = j[Job.id];
      b.textContent = label;
      b.setAttribute('aria-label', `${aria} ${j[Job.name] || j[Job.id]}`);
      actions.append(b);
    };
    button('watch', 'Watch', 'Watch');
    if (!TERMINAL.has(j[Job.state])) button('cancel', 'Cancel', 'Cancel');
    button('rerun', 'Re-run…', 'Re-run with changed settings');
    if (j[Job.links] && j[Job.links][JobLinks.resultExr]) {
      button('exr', 'EXR', 'Download the EXR of');
      button('png', 'PNG', 'Download the PNG of');
    }
    button('curl', 'curl', 'Copy the curl command of');
    return tr;
  }

  async click(e) {
    const b = e.target.closest('button[data-action]');
    if (!b) return;
    const job = this.jobs.find((j) => j[Job.id] === b.dataset.id);
    if (!job) return;
    try {
      switch (b.dataset.action) {
        case 'watch':
          this.onWatch(job);
          break;
        case 'cancel':
          b.disabled = true;
          this.update(await api.cancel(job[Job.id]));
          break;
        case 'rerun':
          this.onRerun(job);
          break;
        case 'exr':
        case 'png':
          await download(job, b.dataset.action);
          break;
        case 'curl':
          this.onCurl(curlCommand(jobBody(job)));
          break;
      }
    } catch (err) {
      b.disabled = false;
      this.onError(`${b.textContent} ${job[Job.id]}: ${describeError(err)}`);
    }
  }
}

// The request body that made the job (settings as stored, which include defaults).
export function jobBody(job) {
  const body = { [JobCreate.scene]: job[Job.scene], [JobCreate.settings]: job[Job.settings] };
  if (job[Job.name]) body[JobCreate.name] = job[Job.name];
  if (job[Job.priority]) body[JobCreate.priority] = job[Job.priority];
  return body;
}

async function download(job, kind) {
  const blob = await api.file(job[Job.id], `result.${kind}`);
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = `${job[Job.id]}.${kind}`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

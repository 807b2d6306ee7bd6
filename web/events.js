// A job's server-sent events (GET /api/v1/jobs/{id}/events), read with fetch rather
// than EventSource because EventSource cannot send the Authorization header. Like
// EventSource it reconnects on its own, resuming with Last-Event-ID; unlike it, it
// stops once the job is finished and the server has closed the stream.

const TERMINAL = new Set(['done', 'failed', 'cancelled']);

export class JobEvents {
  // onEvent(type, data, id); onState('connecting' | 'open' | 'reconnecting' | 'closed' | 'error', detail)
  constructor(url, { headers, onEvent, onState }) {
    this.url = url;
    this.headers = headers;
    this.onEvent = onEvent;
    this.onState = onState;
    this.lastId = 0;
    this.finished = false;
    this.controller = null;
    this.stopped = false;
  }

  start() {
    this.loop();
    return this;
  }

  stop() {
    this.stopped = true;
    if (this.controller) this.controller.abort();
  }

  async loop() {
    let delay = 500;
    while (!this.stopped) {
      this.onState(this.lastId ? 'reconnecting' : 'connecting');
      this.controller = new AbortController();
      try {
        const headers = { ...this.headers(), Accept: 'text/event-stream' };
        if (this.lastId) headers['Last-Event-ID'] = String(this.lastId);
        const res = await fetch(this.url, { headers, signal: this.controller.signal, cache: 'no-store' });
        if (!res.ok) {
          let message = `HTTP ${res.status}`;
          try {
            message = (await res.json()).error.message;
          } catch {
            // keep the status
          }
          if (res.status === 404 || res.status === 401 || res.status === 403) {
            this.onState('error', message);
            return;
          }
          throw new Error(message);
        }
        this.onState('open');
        delay = 500;
        await this.read(res.body);
        if (this.finished) {
          this.onState('closed');
          return;
        }
      } catch (e) {
        if (this.stopped) return;
        this.onState('reconnecting', e.message);
      }
      if (this.stopped) return;
      await this.pause(delay);
      delay = Math.min(delay * 2, 8000);
    }
  }

  // Waits before a reconnect: `ms`, or less when the browser says it is back online.
  pause(ms) {
    return new Promise((resolve) => {
      const done = () => {
        clearTimeout(timer);
        window.removeEventListener('online', done);
        resolve();
      };
      const timer = setTimeout(done, ms);
      window.addEventListener('online', done);
    });
  }

  async read(body) {
    const reader = body.getReader();
    const decoder = new TextDecoder();
    let buffer = '';
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      buffer += decoder.decode(value, { stream: true });
      let end;
      while ((end = buffer.search(/\r?\n\r?\n/)) >= 0) {
        const block = buffer.slice(0, end);
        buffer = buffer.slice(end).replace(/^\r?\n\r?\n/, '');
        this.dispatch(block);
      }
    }
  }

  dispatch(block) {
    let id = null;
    let type = 'message';
    const data = [];
    for (const line of block.split(/\r?\n/)) {
      if (!line || line.startsWith(':')) continue;
      const colon = line.indexOf(':');
      const field = colon < 0 ? line : line.slice(0, colon);
      const value = colon < 0 ? '' : line.slice(colon + 1).replace(/^ /, '');
      if (field === 'id') id = value;
      else if (field === 'event') type = value;
      else if (field === 'data') data.push(value);
    }
    if (!data.length) return;
    if (id !== null && /^\d+$/.test(id)) this.lastId = Number(id);
    let parsed;
    try {
      parsed = JSON.parse(data.join('\n'));
    } catch {
      return;
    }
    if (type === 'state' && TERMINAL.has(parsed.state)) this.finished = true;
    this.onEvent(type, parsed, this.lastId);
  }
}

// The HTTP client of api/openapi.yaml: the bearer token (kept in localStorage), every
// error body turned into an ApiError with a readable message, and the curl command
// that does what the page does.

const TOKEN_KEY = 'photonfarm.clientToken';

export function token() {
  return localStorage.getItem(TOKEN_KEY) || '';
}

// Saved once, even empty (a --no-auth server): before that the page asks for it
// rather than provoking 401s.
export function tokenSaved() {
  return localStorage.getItem(TOKEN_KEY) !== null;
}

export function setToken(value) {
  localStorage.setItem(TOKEN_KEY, value);
}

export function authHeaders(extra = {}) {
  const t = token();
  return t ? { ...extra, Authorization: `Bearer ${t}` } : { ...extra };
}

// {"error": {"code", "message", "details"}} of the server, or a network failure (status 0).
export class ApiError extends Error {
  constructor(status, code, message, details = null) {
    super(message);
    this.status = status;
    this.code = code;
    this.details = details;
  }
}

// One line a person can act on.
export function describeError(err) {
  if (!(err instanceof ApiError)) return String(err && err.message ? err.message : err);
  let text = err.message;
  const pointer = err.details && typeof err.details === 'object' ? err.details.pointer : '';
  if (pointer && !text.includes(pointer)) text += ` (at ${pointer})`;
  if (err.status === 401) text += ' — enter a client token at the top of the page';
  if (err.status === 403) text += ' — this token is not a client token';
  return err.status ? `${text} [HTTP ${err.status} ${err.code}]` : text;
}

async function request(method, path, { body, type, headers = {}, as = 'json' } = {}) {
  let res;
  try {
    res = await fetch(path, {
      method,
      body,
      headers: authHeaders(type ? { ...headers, 'Content-Type': type } : headers),
    });
  } catch (e) {
    throw new ApiError(0, 'network', `cannot reach the server (${e.message})`);
  }
  if (!res.ok) {
    let code = `http_${res.status}`;
    let message = res.statusText || `HTTP ${res.status}`;
    let details = null;
    try {
      const j = await res.json();
      if (j && j.error) ({ code, message, details } = j.error);
    } catch {
      // not JSON: keep the status text
    }
    throw new ApiError(res.status, code, message, details);
  }
  if (res.status === 204) return null;
  if (as === 'blob') return res.blob();
  if (as === 'arrayBuffer') return res.arrayBuffer();
  return res.json();
}

export const api = {
  schema: () => request('GET', '/api/v1/schema/render-settings'),
  uploadScene: (file) =>
    request('POST', '/api/v1/scenes', {
      body: file,
      type: /\.gltf$/i.test(file.name) ? 'model/gltf+json' : 'model/gltf-binary',
    }),
  // A .gltf with its files: multipart/form-data, one part "file" per file, the
  // filename its path relative to the scene folder ([{file, path}]).
  uploadSceneFiles: (parts) => {
    const form = new FormData();
    for (const p of parts) form.append('file', p.file, p.path);
    return request('POST', '/api/v1/scenes', { body: form });
  },
  createJob: (body) =>
    request('POST', '/api/v1/jobs', {
      body: JSON.stringify(body),
      type: 'application/json',
      headers: { 'Idempotency-Key': crypto.randomUUID ? crypto.randomUUID() : `${Date.now()}-${Math.random()}` },
    }),
  listJobs: (limit = 50) => request('GET', `/api/v1/jobs?limit=${limit}`),
  job: (id) => request('GET', `/api/v1/jobs/${encodeURIComponent(id)}`),
  cancel: (id) => request('POST', `/api/v1/jobs/${encodeURIComponent(id)}/cancel`),
  // Every tile newer than version `since`, one binary TileSet (api/openapi.yaml).
  tiles: (id, since) =>
    request('GET', `/api/v1/jobs/${encodeURIComponent(id)}/tiles?since=${since}`, { as: 'arrayBuffer' }),
  file: (id, name) => request('GET', `/api/v1/jobs/${encodeURIComponent(id)}/${name}`, { as: 'blob' }),
};

function shellQuote(s) {
  return `'${String(s).replace(/'/g, `'\\''`)}'`;
}

// The curl command that creates the same job (the token stays in the environment).
export function curlCommand(jobBody) {
  const origin = location.origin;
  const auth = token() ? ` -H "Authorization: Bearer $PHOTONFARM_CLIENT_TOKEN"` : '';
  return (
    `curl${auth} -H 'Content-Type: application/json' -d ${shellQuote(JSON.stringify(jobBody))} ` +
    `${origin}/api/v1/jobs`
  );
}

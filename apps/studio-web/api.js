// The studio's JSON API (docs/studio.md): every call returns the parsed body
// or throws an Error carrying the server's message.

// With accounts (docs/studio.md, "Accounts"): the session's CSRF token, sent
// with every write; the session itself is an HttpOnly cookie.
let csrfToken = '';
export function setCsrfToken(token) { csrfToken = token || ''; }

async function call(method, path, body, rawType) {
  const options = { method, headers: {} };
  if (method !== 'GET' && csrfToken) options.headers['X-CSRF-Token'] = csrfToken;
  if (rawType) {
    options.headers['Content-Type'] = rawType;
    options.body = body;
  } else if (body !== undefined) {
    options.headers['Content-Type'] = 'application/json';
    options.body = JSON.stringify(body);
  }
  const res = await fetch(path, options);
  const text = await res.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = null; }
  if (!res.ok) {
    const err = new Error((data && data.error) || `${method} ${path}: HTTP ${res.status}`);
    err.status = res.status;
    err.problems = (data && data.problems) || [];
    throw err;
  }
  return data;
}

export const api = {
  health: () => call('GET', '/api/health'),
  library: () => call('GET', '/api/library'),
  pose: shape => call('POST', '/api/pose', shape),
  listSigns: (q, limit = 50) => call('GET', `/api/signs?q=${encodeURIComponent(q)}&limit=${limit}`),
  sign: id => call('GET', `/api/signs/${id}`),
  createSign: content => call('POST', '/api/signs', content),
  reviseSign: (id, content) => call('PUT', `/api/signs/${id}`, content),
  history: id => call('GET', `/api/signs/${id}/revisions`),
  restore: (id, n, transcriber) => call('POST', `/api/signs/${id}/revisions/${n}/restore`, { transcriber }),
  importLexicon: (text, format) =>
    call('POST', `/api/import?format=${format}`, text, format === 'csv' ? 'text/csv' : 'application/json'),
  spell: (text, lettersPerSecond, hand) =>
    call('POST', '/api/spell', { text, letters_per_second: lettersPerSecond, hand }),
  nearSigns: (shape, limit = 10) => call('POST', '/api/search/handshape', { handshape: shape, limit }),
  me: () => call('GET', '/api/me'),
  login: (name, password) => call('POST', '/api/login', { name, password }),
  logout: () => call('POST', '/api/logout'),
  review: (id, n, verdict, comment) =>
    call('POST', `/api/signs/${id}/revisions/${n}/review`, { verdict, comment }),
};

// The REST API of hem serve (docs/api.md): JSON in and out, errors as ApiError with the
// server's {"error": {"code", "message"}}. Writes carry the API token once one is known; a 401
// asks for it and sends the request again.

import { askToken, storedToken } from './token.js';

export class ApiError extends Error {
  // detail: the server's whole error object (an import's also names its profile).
  constructor(status, code, message, detail = {}) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.code = code;
    this.detail = detail;
  }
}

// Sends a request; returns {status, headers, body} (body parsed when JSON, else text).
export async function send(method, path, { json, text, contentType } = {}) {
  const init = { method, headers: {} };
  if (json !== undefined) {
    init.body = JSON.stringify(json);
    init.headers['Content-Type'] = 'application/json';
  } else if (text !== undefined) {
    init.body = text;
    init.headers['Content-Type'] = contentType || 'text/plain';
  }
  for (;;) {
    const token = method === 'GET' ? null : storedToken();
    if (token) init.headers.Authorization = `Bearer ${token}`;
    try {
      return await once(path, init);
    } catch (error) {
      if (!(error instanceof ApiError && error.status === 401) || !(await askToken(error.message))) throw error;
    }
  }
}

async function once(path, init) {
  let response;
  try {
    response = await fetch(path, init);
  } catch (error) {
    throw new ApiError(0, 'network', `the server did not answer (${error.message})`);
  }
  const type = response.headers.get('Content-Type') || '';
  const body = type.includes('json') ? await response.json() : await response.text();
  if (!response.ok) {
    const detail = body && body.error ? body.error : { code: `http_${response.status}`, message: response.statusText };
    throw new ApiError(response.status, detail.code, detail.message, detail);
  }
  return { status: response.status, headers: response.headers, body };
}

export const getJson = async (path) => (await send('GET', path)).body;
export const getText = async (path) => (await send('GET', path)).body;
export const postJson = async (path, json = {}) => (await send('POST', path, { json })).body;
export const postCsv = async (path, text) =>
  (await send('POST', path, { text, contentType: 'text/csv' })).body;

// Which endpoints this server has, read once from GET /api/openapi.json, so that the page asks
// only for what exists (no 404 in the console when the server is older than the page).

let paths = null;

export async function loadCapabilities() {
  if (paths) return;
  try {
    const response = await fetch('/api/openapi.json');
    paths = response.ok ? (await response.json()).paths || {} : {};
  } catch {
    paths = {};
  }
}

// hasEndpoint('get', '/api/samples/{id}/diagnoses')
export function hasEndpoint(method, path) {
  return Boolean(paths && paths[path] && paths[path][method.toLowerCase()]);
}

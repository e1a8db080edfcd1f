// Hash routes: #/ (samples), #/samples/{id}, #/compare[/{figure}], #/rig, #/new.

const routes = [
  [/^#?\/?$/, () => ({ view: 'samples' })],
  [/^#\/samples\/(\d+)$/, (m) => ({ view: 'sample', id: Number(m[1]) })],
  [/^#\/compare(?:\/(\d))?$/, (m) => ({ view: 'compare', figure: m[1] || '5' })],
  [/^#\/rig$/, () => ({ view: 'rig' })],
  [/^#\/new$/, () => ({ view: 'new' })],
];

export function currentRoute() {
  const hash = window.location.hash || '#/';
  for (const [pattern, make] of routes) {
    const match = pattern.exec(hash);
    if (match) return make(match);
  }
  return { view: 'missing', hash };
}

export function onRouteChange(handler) {
  window.addEventListener('hashchange', () => handler(currentRoute()));
}

export function go(hash) {
  if (window.location.hash === hash) window.dispatchEvent(new HashChangeEvent('hashchange'));
  else window.location.hash = hash;
}

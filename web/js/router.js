// Hash routes: #/ (samples), #/samples/{id}, #/compare[/{figure}], #/rig, #/new, and help:
// #/help, #/help/{page} (docs/{page}.md), #/help/effects/{id} (one effect of the catalogue).

const routes = [
  [/^#?\/?$/, () => ({ view: 'samples' })],
  [/^#\/samples\/(\d+)$/, (m) => ({ view: 'sample', id: Number(m[1]) })],
  [/^#\/compare(?:\/(\d))?$/, (m) => ({ view: 'compare', figure: m[1] || '5' })],
  [/^#\/rig$/, () => ({ view: 'rig' })],
  [/^#\/new$/, () => ({ view: 'new' })],
  [/^#\/help$/, () => ({ view: 'help' })],
  [/^#\/help\/effects\/([a-z_]+)$/, (m) => ({ view: 'help', effect: m[1] })],
  [/^#\/help\/([a-z0-9-]+)$/, (m) => ({ view: 'help', page: m[1] })],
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

// The hem dashboard: plain ES modules, no build step. The views are in js/; this file routes
// between them.

import { getJson } from './js/api.js';
import { loadCapabilities } from './js/capabilities.js';
import { compareView } from './js/compare-view.js';
import { h } from './js/dom.js';
import { loadEffects } from './js/effects.js';
import { helpEffectView, helpIndexView, helpPageView } from './js/help-view.js';
import { newSampleView } from './js/new-sample-view.js';
import { rigView } from './js/rig-view.js';
import { currentRoute, go, onRouteChange } from './js/router.js';
import { samplesView } from './js/samples-view.js';
import { sampleView } from './js/sample-view.js';

const main = document.getElementById('main');
let shown = 0;

// The samples the Compare view offers: the 200 most recently changed that have runs (the list
// view pages and searches through all of them), in id order as the figures take them.
const compareCandidates = async () =>
  (await getJson('/api/samples?min_runs=1&sort=-changed&limit=200')).samples.sort((a, b) => a.id - b.id);

function markNavigation(route) {
  for (const link of document.querySelectorAll('header nav a')) {
    const current = link.dataset.view === route.view || (link.dataset.view === 'samples' && route.view === 'sample');
    if (current) link.setAttribute('aria-current', 'page'); else link.removeAttribute('aria-current');
  }
}

async function build(route) {
  switch (route.view) {
    case 'samples':
      return samplesView();
    case 'sample':
      return sampleView(route.id, { reload: () => show(currentRoute(), { keepScroll: true }) });
    case 'compare':
      return compareView(await compareCandidates(), { figure: route.figure });
    case 'rig':
      return rigView({ onCreated: (sample) => go(`#/samples/${sample.id}`) });
    case 'help':
      if (route.effect) return helpEffectView(route.effect);
      return route.page ? helpPageView(route.page) : helpIndexView();
    case 'new':
      return newSampleView({ onCreated: (sample) => go(`#/samples/${sample.id}`) });
    default:
      return h('section', { class: 'view' }, h('h2', { tabindex: '-1' }, 'Not found'),
        h('p', {}, `Nothing at ${route.hash}. `, h('a', { href: '#/' }, 'All samples')));
  }
}

async function show(route, { keepScroll = false } = {}) {
  const request = ++shown;
  markNavigation(route);
  main.setAttribute('aria-busy', 'true');
  let view;
  try {
    view = await build(route);
  } catch (error) {
    view = h('section', { class: 'view' }, h('h2', { tabindex: '-1' }, 'Something went wrong'),
      h('p', { role: 'alert', class: 'error' }, error.message));
  }
  if (request !== shown) return;
  const scroll = window.scrollY;
  main.replaceChildren(view);
  main.setAttribute('aria-busy', 'false');
  const heading = view.querySelector('h2');
  document.title = `${heading ? heading.textContent : 'hem'} · hem`;
  if (keepScroll) window.scrollTo(0, scroll);
  else if (heading) heading.focus({ preventScroll: false });
}

// A file dropped outside a drop zone must not replace the page.
for (const type of ['dragover', 'drop']) {
  window.addEventListener(type, (event) => { if (!event.target.closest('.dropzone')) event.preventDefault(); });
}

await Promise.all([loadCapabilities(), loadEffects()]);
onRouteChange((route) => show(route));
show(currentRoute());

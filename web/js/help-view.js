// The Help view: the project's own docs (GET /api/docs, docs/*.md rendered in the page) and a
// page per effect built from the catalogue (GET /api/effects). Served by hem serve itself, so
// it works offline and says what this server does.

import { getJson, getText } from './api.js';
import { h, table } from './dom.js';
import { effectHelpHref, effects, findEffect } from './effects.js';
import { renderMarkdown } from './markdown.js';

const sig3 = (v) => Number(v.toPrecision(3));
// What each kind of term is (GET /api/effects, `kind`).
const kindWords = {
  physical_effect: 'In the mount',
  rig_artefact: 'A measurement artefact of the rig',
  nuisance: 'A nuisance of real data, never named as a cause',
};

function helpNav(pages, current) {
  return h('nav', { class: 'help-nav', 'aria-label': 'help pages' },
    h('a', { href: '#/help', 'aria-current': current === null ? 'page' : null }, 'Help'),
    pages.map((p) => h('a', { href: `#/help/${p.name}`, 'aria-current': current === p.name ? 'page' : null }, p.title)));
}

async function pages() {
  try {
    return (await getJson('/api/docs')).pages;
  } catch {
    return [];
  }
}

export async function helpIndexView() {
  const list = await pages();
  return h('section', { class: 'view help', 'aria-labelledby': 'help-title' },
    h('div', { class: 'view-head' }, h('h2', { id: 'help-title', tabindex: '-1' }, 'Help')),
    helpNav(list, null),
    h('p', {}, 'How hem measures, identifies, models and diagnoses hydraulic engine mounts: the same pages as docs/ in the repository.'),
    h('ul', { class: 'help-pages' }, list.map((p) => h('li', {}, h('a', { href: `#/help/${p.name}` }, p.title)))),
    h('h3', {}, 'The effects the paper\'s model leaves out'),
    h('ul', { class: 'help-effects' }, effects().map((e) => h('li', {},
      h('a', { href: effectHelpHref(e.id) }, e.label), ' ', h('code', {}, e.id), `: ${e.summary}`))));
}

export async function helpPageView(name) {
  const [list, text] = await Promise.all([pages(), getText(`/api/docs/${name}`)]);
  const blocks = renderMarkdown(text);
  const first = blocks[0] && blocks[0].tagName === 'H2' ? blocks.shift() : h('h2', {}, name);
  first.id = 'help-title';
  first.tabIndex = -1;
  return h('section', { class: 'view help', 'aria-labelledby': 'help-title', 'data-help-page': name },
    h('div', { class: 'view-head' }, first), helpNav(list, name), h('article', { class: 'markdown' }, blocks));
}

export async function helpEffectView(id) {
  const effect = findEffect(id);
  if (!effect) {
    return h('section', { class: 'view help' }, h('h2', { tabindex: '-1' }, 'No such effect'),
      h('p', {}, `No effect ${id}. `, h('a', { href: '#/help/effects' }, 'All effects')));
  }
  const list = await pages();
  const rows = effect.parameters.map((p) => [
    h('code', {}, p.element === undefined ? p.key : `elements[${p.element}].${p.key}`), p.label,
    p.unit_si, p.unit_display,
    `${sig3(p.typical_si[0] / p.display_scale)}-${sig3(p.typical_si[1] / p.display_scale)}`,
    p.optional ? 'optional' : String(sig3(p.default_si / p.display_scale)),
  ]);
  return h('section', { class: 'view help', 'aria-labelledby': 'help-title', 'data-help-effect': id },
    h('div', { class: 'view-head' }, h('h2', { id: 'help-title', tabindex: '-1' }, `${effect.label} `, h('code', {}, effect.id))),
    helpNav(list, null),
    h('p', { class: 'muted' }, `${kindWords[effect.kind] ?? 'In the mount'}: ${effect.summary}.`),
    h('p', {}, effect.text),
    h('dl', { class: 'effect-facts' },
      h('dt', {}, 'law added to the time-domain model'), h('dd', {}, h('code', {}, effect.equation)),
      h('dt', {}, 'realistic range'), h('dd', {}, effect.range),
      h('dt', {}, 'where it shows'), h('dd', {}, effect.shows)),
    table(['hem-params key', 'symbol', 'SI unit', 'typed in', 'typical', 'default'], rows,
      { caption: 'Parameters (typical values for the paper\'s mounts, in the unit typed)', className: 'effect-params' }),
    h('p', {}, 'In a hem-params file: ', h('code', {}, `"effects": {"${effect.id}": {…}}`),
      '; on the command line ', h('code', {}, `hem effects ${effect.id}`), '.'),
    h('p', {}, h('a', { href: '#/help/effects' }, 'All effects and nuisances'), ' · ', h('a', { href: '#/help/diagnosis' }, 'How the diagnosis finds them')));
}

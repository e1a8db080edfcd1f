// The sample list, a page at a time from the server (GET /api/samples: limit, offset, sort,
// name_contains, kind): a lab's store holds 10^5 samples, so the page never holds them all. A
// name search, a kind filter, sortable columns (newest change first by default) and a pager;
// the query is kept for the session, so that coming back from a sample finds the list as left.

import { getJson } from './api.js';
import { h, table } from './dom.js';
import { csvButton } from './export.js';
import { dateTime, kindLabel, kindLabels } from './format.js';

const pageSize = 50;
const storageKey = 'hem.samples.query';
const columns = [
  { label: '#', sort: 'id' },
  { label: 'name', sort: 'name' },
  { label: 'kind' },
  { label: 'runs' },
  { label: 'last change', sort: 'changed' },
];
const defaults = { q: '', kind: '', sort: '-changed', offset: 0 };

function savedQuery() {
  try {
    return { ...defaults, ...JSON.parse(sessionStorage.getItem(storageKey) || '{}') };
  } catch {
    return { ...defaults };
  }
}

export function listPath(state) {
  const query = new URLSearchParams({ limit: String(pageSize), sort: state.sort });
  if (state.offset) query.set('offset', String(state.offset));
  if (state.q.trim()) query.set('name_contains', state.q.trim());
  if (state.kind) query.set('kind', state.kind);
  return `/api/samples?${query}`;
}

export async function samplesView() {
  const state = savedQuery();
  const holder = h('div', { class: 'table-wrap' });
  const heading = h('h2', { id: 'samples-title', tabindex: '-1' }, 'Samples');
  const status = h('p', { class: 'pager-status', role: 'status', 'aria-live': 'polite' });
  // While hem serve makes the demo data (its first start on a new database), how far it is; the
  // list reloads until they are all stored.
  const seeding = h('p', { class: 'seeding', role: 'status', hidden: true });
  const previous = h('button', { type: 'button', class: 'pager-previous', onclick: () => turn(-1) }, '← Previous');
  const next = h('button', { type: 'button', class: 'pager-next', onclick: () => turn(1) }, 'Next →');
  const search = h('input', {
    type: 'search', id: 'sample-search', value: state.q, placeholder: 'name contains…', autocomplete: 'off',
    oninput: () => { clearTimeout(search.timer); search.timer = setTimeout(() => requery({ q: search.value }), 250); },
  });
  const filter = h('select', { id: 'kind-filter', onchange: () => requery({ kind: filter.value }) },
    h('option', { value: '' }, 'all kinds'),
    Object.entries(kindLabels).map(([id, label]) => h('option', { value: id }, label)));
  filter.value = state.kind;
  let shown = 0;

  function requery(change) {
    Object.assign(state, change, { offset: 0 });
    return load();
  }

  function turn(direction) {
    state.offset = Math.max(0, state.offset + direction * pageSize);
    return load();
  }

  // A sortable column's header is a button: the current sort flips its direction; another
  // column sorts names A-Z and the rest newest first.
  function header(column) {
    if (!column.sort) return h('span', {}, column.label);
    const current = state.sort.replace(/^-/, '') === column.sort;
    const descending = state.sort.startsWith('-');
    const natural = column.sort === 'name' ? column.sort : `-${column.sort}`;
    const flipped = descending ? column.sort : `-${column.sort}`;
    return h('button', {
      type: 'button', class: 'sort', 'data-sort': column.sort,
      onclick: () => requery({ sort: current ? flipped : natural }),
    }, column.label, h('span', { 'aria-hidden': 'true' }, current ? (descending ? ' ▼' : ' ▲') : ''));
  }

  async function load() {
    const request = ++shown;
    sessionStorage.setItem(storageKey, JSON.stringify(state));
    const [page, health] = await Promise.all([getJson(listPath(state)), getJson('/api/health')]);
    if (request !== shown) return;  // a newer query answered first
    seeding.hidden = !health.seeding;
    if (health.seeding) {
      seeding.textContent = `Making the demo data on the virtual rig: ${health.seeding.done} of `
        + `${health.seeding.total} samples stored; they appear as they come.`;
      setTimeout(() => { if (holder.isConnected && request === shown) load(); }, 2000);
    }
    if (!page.samples.length && state.offset > 0 && page.total > 0) {
      state.offset = Math.floor((page.total - 1) / pageSize) * pageSize;  // past the end: the last page
      await load();
      return;
    }
    render(page);
  }

  function render(page) {
    const rows = page.samples.map((s) => [
      String(s.id),
      h('a', { href: `#/samples/${s.id}` }, s.name),
      h('span', { 'data-csv': s.kind }, kindLabel(s.kind)),
      String(s.run_count),
      h('time', { datetime: s.last_change_at }, dateTime(s.last_change_at)),
    ]);
    const list = table(columns.map(header), rows, { className: 'samples' });
    list.id = 'samples';
    const sortedBy = state.sort.replace(/^-/, '');
    list.querySelectorAll('thead th').forEach((th, i) => {
      th.dataset.csv = columns[i].label;
      if (columns[i].sort === sortedBy) th.setAttribute('aria-sort', state.sort.startsWith('-') ? 'descending' : 'ascending');
    });
    const filtered = state.q.trim() || state.kind;
    holder.replaceChildren(page.samples.length ? list
      : h('p', { class: 'muted' }, filtered ? 'No sample matches the search.'
        : 'No samples yet: run the virtual rig or create a sample and upload its runs.'));
    heading.textContent = `Samples (${page.total})`;
    const first = page.total ? page.offset + 1 : 0;
    status.textContent = `${first}–${page.offset + page.samples.length} of ${page.total}`;
    previous.disabled = page.offset === 0;
    next.disabled = page.next === null;
  }

  await load();
  return h('section', { class: 'view', 'aria-labelledby': 'samples-title' },
    h('div', { class: 'view-head' }, heading,
      h('div', { class: 'toolbar' },
        h('label', { class: 'field inline', for: 'sample-search' }, 'Search ', search),
        h('label', { class: 'field inline', for: 'kind-filter' }, 'Show ', filter),
        csvButton(() => holder.querySelector('table'), () => 'hem-samples'),
        h('a', { class: 'button', href: '#/new' }, 'New sample'),
        h('a', { class: 'button', href: '#/rig' }, 'Virtual rig…'))),
    seeding,
    holder,
    h('nav', { class: 'pager', 'aria-label': 'pages of the sample list' }, previous, status, next));
}

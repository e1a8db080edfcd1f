// The sample list: every stored sample with its kind, number of runs and last change; a kind
// filter; links to the sample pages.

import { h, table } from './dom.js';
import { csvButton } from './export.js';
import { dateTime, kindLabel, kindLabels } from './format.js';

export function samplesView(samples) {
  const holder = h('div', { class: 'table-wrap' });
  const filter = h('select', { id: 'kind-filter', onchange: render },
    h('option', { value: '' }, 'all kinds'),
    Object.entries(kindLabels).map(([id, label]) => h('option', { value: id }, label)));

  function render() {
    const shown = samples.filter((s) => !filter.value || s.kind === filter.value);
    const rows = shown.map((s) => [
      String(s.id),
      h('a', { href: `#/samples/${s.id}` }, s.name),
      h('span', { 'data-csv': s.kind }, kindLabel(s.kind)),
      String(s.run_count),
      h('time', { datetime: s.last_change_at }, dateTime(s.last_change_at)),
    ]);
    const list = table(['#', 'name', 'kind', 'runs', 'last change'], rows, { className: 'samples' });
    list.id = 'samples';
    holder.replaceChildren(shown.length ? list
      : h('p', { class: 'muted' }, 'No samples yet: run the virtual rig or create a sample and upload its runs.'));
  }
  render();

  return h('section', { class: 'view', 'aria-labelledby': 'samples-title' },
    h('div', { class: 'view-head' },
      h('h2', { id: 'samples-title', tabindex: '-1' }, `Samples (${samples.length})`),
      h('div', { class: 'toolbar' },
        h('label', { class: 'field inline', for: 'kind-filter' }, 'Show ', filter),
        csvButton(() => holder.querySelector('table'), () => 'hem-samples'),
        h('a', { class: 'button', href: '#/new' }, 'New sample'),
        h('a', { class: 'button', href: '#/rig' }, 'Virtual rig…'))),
    holder);
}

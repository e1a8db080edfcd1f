// The fixed points P, Q, R, S, T of a sample's measured curves (GET /api/samples/{id}/fixed-points)
// as a table: where the curves of all amplitudes cross, on which property, how tightly.

import { getJson } from './api.js';
import { h, table } from './dom.js';
import { csvButton } from './export.js';
import { property, sig, slug } from './format.js';

// The property each fixed point is a crossing of (Eq. 1), its label and display unit from the
// one list of properties; the server gives the values in those units (docs/formats.md).
const crossingOf = { P: 'K', Q: 'k', S: 'k2', R: 'phi', T: 'b' };

export function fixedPointsCard(sample) {
  const body = h('div', { class: 'table-wrap' }, h('p', { class: 'muted' }, 'Finding the fixed points…'));
  const element = h('section', { class: 'card', 'aria-labelledby': `fp-${sample.id}` },
    h('div', { class: 'card-head' }, h('h3', { id: `fp-${sample.id}` }, 'Fixed points'),
      csvButton(() => body.querySelector('table'), () => `${slug(sample.name)}-fixed-points`)),
    body);

  getJson(`/api/samples/${sample.id}/fixed-points`).then((fixed) => {
    const rows = [];
    for (const label of ['P', 'Q', 'R', 'S', 'T']) {
      for (const point of fixed[label] || []) {
        const { label: prop, unit } = property(crossingOf[label]);
        rows.push([`${label} (${prop})`, sig(point.frequency_hz, 4), `${sig(point.value, 4)} ${unit}`,
          sig(point.spread_hz, 2), String(point.crossings)]);
      }
    }
    body.replaceChildren(rows.length
      ? table(['point', 'f (Hz)', 'value', 'spread (Hz)', 'crossings'], rows, { className: 'numeric fixed-points' })
      : h('p', { class: 'muted' }, 'No fixed point: the curves of different amplitudes do not cross (a main rubber, or a single amplitude).'));
  }).catch((error) => {
    body.replaceChildren(h('p', { role: 'alert', class: 'error' }, error.message));
  });
  return element;
}

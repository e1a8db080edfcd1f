// The identification card of a sample: run the PIM and the global fit, show the table, and let
// the plots overlay the identified model (the server stores it as the sample's latest model).

import { postJson } from './api.js';
import { h } from './dom.js';
import { csvButton } from './export.js';
import { slug } from './format.js';
import { decouplerTable, identificationNotes, identificationTable } from './identification-table.js';

export function identificationCard(sample, rubber, track, { onModelChanged }) {
  const status = h('p', { class: 'status', role: 'status' });
  const result = h('div', { class: 'table-wrap' });
  const button = h('button', { type: 'button', class: 'primary', onclick: run }, 'Identify');
  const heading = `id-${sample.id}`;
  const element = h('section', { class: 'card', 'aria-labelledby': heading },
    h('div', { class: 'card-head' }, h('h3', { id: heading }, 'Identification: PIM and global fit'),
      csvButton(() => result.querySelector('table'), () => `${slug(sample.name)}-identification`)),
    h('p', { class: 'muted' }, 'The paper\'s parameter identification method from the fixed points, the same corrected for its k∞ bias, and a global least-squares fit of all points; values ± one standard deviation.'),
    h('div', { class: 'actions' }, rubber.element, track.element, button),
    status, result);

  if (sample.kind === 'rubber') {
    button.disabled = true;
    status.textContent = 'A main rubber alone has no fluid path to identify; use it as the main rubber of the other samples.';
  }

  async function run() {
    button.disabled = true;
    status.className = 'status';
    status.textContent = 'Identifying…';
    try {
      const report = await postJson(`/api/samples/${sample.id}/identify`, { ...rubber.body(), ...track.body() });
      result.replaceChildren(...[identificationTable(report), identificationNotes(report), decouplerTable(report)].filter(Boolean));
      status.textContent = `Identified; the plots now overlay this model (model ${report.model_id}).`;
      onModelChanged();
    } catch (error) {
      status.className = 'status error';
      status.textContent = `Identification failed: ${error.message}`;
    } finally {
      button.disabled = false;
    }
  }

  return { element };
}

// A new, empty sample (POST /api/samples) for uploading measured runs: name, kind and the
// geometry an engineer knows (track or orifice, fluid).

import { postJson } from './api.js';
import { h } from './dom.js';
import { kindLabels } from './format.js';

const geometry = [
  { key: 'Ai_m2', label: 'Ai, track cross-section', unit: 'mm²', scale: 1e-6, value: 56.9 },
  { key: 'li_m', label: 'li, track length', unit: 'mm', scale: 1e-3, value: 216.59 },
  { key: 'di_m', label: 'di, hydraulic diameter', unit: 'mm', scale: 1e-3, value: 7.98 },
  { key: 'rho_kg_per_m3', label: 'ρ, fluid density', unit: 'kg/m³', scale: 1, value: 980 },
  { key: 'mu_pa_s', label: 'μ, fluid viscosity', unit: 'Pa·s', scale: 1, value: 0.02 },
];

export function newSampleView({ onCreated }) {
  const name = h('input', { id: 'new-name', type: 'text', required: true, autocomplete: 'off' });
  const kind = h('select', { id: 'new-kind' },
    Object.entries(kindLabels).map(([id, label]) => h('option', { value: id }, label)));
  kind.value = 'inertia_track';
  const inputs = geometry.map((g) => h('input', { id: `new-${g.key}`, type: 'number', step: 'any', min: 0, value: g.value }));
  const error = h('div', { class: 'form-error', role: 'alert' });
  const form = h('form', { class: 'rig-form', novalidate: true },
    h('div', { class: 'field-row' },
      h('div', { class: 'field wide' }, h('label', { for: 'new-name' }, 'name'), name),
      h('div', { class: 'field' }, h('label', { for: 'new-kind' }, 'kind'), kind)),
    h('h3', {}, 'Known geometry and fluid (leave empty if unknown)'),
    h('div', { class: 'field-row' }, geometry.map((g, i) => h('div', { class: 'field' },
      h('label', { for: inputs[i].id }, g.label),
      h('span', { class: 'with-unit' }, inputs[i], h('span', { class: 'unit' }, g.unit))))),
    error,
    h('div', { class: 'actions' }, h('button', { type: 'submit', class: 'primary' }, 'Create the sample')));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    error.replaceChildren();
    if (!name.value.trim()) {
      error.replaceChildren(h('p', {}, 'name: give the sample a name'));
      name.focus();
      return;
    }
    const body = { name: name.value.trim(), kind: kind.value, geometry: {} };
    geometry.forEach((g, i) => { if (inputs[i].value !== '') body.geometry[g.key] = Number(inputs[i].value) * g.scale; });
    try {
      onCreated(await postJson('/api/samples', body));
    } catch (failure) {
      error.replaceChildren(h('p', {}, `Not created: ${failure.message}`));
    }
  });
  return h('section', { class: 'view', 'aria-labelledby': 'new-title' },
    h('div', { class: 'view-head' }, h('h2', { id: 'new-title', tabindex: '-1' }, 'New sample')),
    h('p', { class: 'muted' }, 'Create the sample, then upload its runs (CSV) on its page.'),
    form);
}

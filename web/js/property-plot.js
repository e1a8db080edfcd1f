// A sample's five properties as server-rendered plots in tabs (K, k, k', φ, b): one curve per
// amplitude, the fixed points ringed, the latest model dashed; hover read-outs from the plot's
// JSON series; export as SVG.

import { getJson, getText } from './api.js';
import { hasEndpoint } from './capabilities.js';
import { attachReadout } from './readout.js';
import { inferAxisMap, usable } from './axis-map.js';
import { h, uid } from './dom.js';
import { svgButton } from './export.js';
import { properties, property, short, slug } from './format.js';
import { inlineSvg } from './inline-svg.js';
import { tabList } from './tabs.js';

export function propertyPlot(sample, { initial = 'K' } = {}) {
  const state = { property: initial, log: true, svgText: '', request: 0, hasModel: false };
  const panelId = uid('plot-panel');
  const status = h('p', { class: 'readout', id: uid('readout'), 'aria-live': 'polite' });
  let figure = h('figure', { class: 'plot-figure', 'aria-busy': 'true' });
  const note = h('p', { class: 'plot-note' });
  const tabs = tabList(properties.map((p) => ({ id: p.id, label: p.label, title: p.name })), {
    label: 'property', selected: state.property, controls: panelId,
    onSelect: (id) => { state.property = id; load(); },
  });
  const log = h('input', {
    type: 'checkbox', checked: state.log, onchange: (e) => { state.log = e.target.checked; load(); },
  });
  const element = h('section', { class: 'card plot-card', 'aria-label': 'plots' },
    h('div', { class: 'toolbar' }, tabs.element,
      h('label', { class: 'check' }, log, ' log frequency'),
      svgButton(() => state.svgText, () => `${slug(sample.name)}-${state.property}`)),
    h('div', { role: 'tabpanel', id: panelId, class: 'plot-panel' }, figure, status, note));

  async function load() {
    const request = ++state.request;
    const query = state.log ? '?log=1' : '';
    const base = `/api/samples/${sample.id}/plots/${state.property}`;
    figure.setAttribute('aria-busy', 'true');
    panelLabel();
    try {
      const [svgText, data] = await Promise.all([getText(`${base}.svg${query}`), getJson(`${base}.json`)]);
      if (request !== state.request) return;
      render(svgText, data);
    } catch (error) {
      if (request !== state.request) return;
      figure.replaceChildren(h('p', { role: 'alert', class: 'error' }, `The plot could not be loaded: ${error.message}`));
    } finally {
      if (request === state.request) figure.setAttribute('aria-busy', 'false');
    }
  }

  function panelLabel() {
    element.querySelector('[role=tabpanel]').setAttribute('aria-labelledby', `${panelId}-tab-${state.property}`);
  }

  function render(svgText, data) {
    state.svgText = svgText;
    const svg = inlineSvg(svgText);
    // A fresh figure each time: the read-out's listeners belong to one plot.
    const next = h('figure', { class: 'plot-figure' }, svg);
    figure.replaceWith(next);
    figure = next;
    const p = property(state.property);
    const toPixel = inferAxisMap(svg, data.series, state.log);
    state.hasModel = data.series.some((s) => s.kind === 'model');
    note.textContent = state.hasModel
      ? 'Markers: measured, one colour per amplitude. Dashed: the model (the latest identified or adopted). Rings: fixed points.'
      : 'Markers: measured, one colour per amplitude. Rings: fixed points. No model yet: identify the sample to overlay one.';
    status.textContent = '';
    if (state.hasModel) describeModel();
    if (!toPixel) return;
    const curves = data.series.map((s) => ({
      color: s.color,
      points: s.points.filter(([x, y]) => usable(x, y, state.log)).map(([x, y]) => {
        const [px, py] = toPixel(x, y);
        const what = s.kind === 'model' ? s.label : `${s.label} measured`;
        return { px, py, text: `${what}: ${short(x, 4)} Hz, ${p.label} = ${short(y, 4)} ${p.unit}` };
      }),
    }));
    const marks = data.fixed_points.map((fp) => {
      const [px, py] = toPixel(fp.frequency_hz, fp.value);
      return { px, py, text: `fixed point ${fp.note}` };
    });
    attachReadout(figure, svg, curves, marks, status);
    figure.setAttribute('aria-label', `${p.name} against frequency; arrow keys read the points`);
  }

  // Which model the dashed curves are, where the server lists a sample's models.
  async function describeModel() {
    if (!hasEndpoint('get', '/api/samples/{id}/models')) return;
    try {
      const { models } = await getJson(`/api/samples/${sample.id}/models`);
      const latest = models.at(-1);
      if (latest) note.textContent = note.textContent.replace('(the latest identified or adopted)', `(model ${latest.id}: ${latest.label})`);
    } catch {
      // the note keeps its general wording
    }
  }

  load();
  return { element, refresh: load, hasModel: () => state.hasModel };
}

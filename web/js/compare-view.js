// Samples overlaid on one plot, as in the paper's Figs. 5-8: a colour per sample, a line
// pattern per amplitude, any of the five properties, from the samples' stored points
// (GET /api/samples/{id}/frf).

import { getJson } from './api.js';
import { chartFigure } from './chart-figure.js';
import { fill, h, uid } from './dom.js';
import { figureSamples, figures } from './figures.js';
import { properties, property } from './format.js';
import { palette } from './svg-chart.js';
import { tabList } from './tabs.js';

const column = { K: 'modulus_n_per_mm', k: 'k_n_per_mm', k2: 'k2_n_per_mm', phi: 'loss_angle_deg', b: 'damping_ns_per_mm' };
const axis = {
  K: 'dynamic stiffness modulus K (N/mm)', k: 'in-phase stiffness k (N/mm)',
  k2: "out-of-phase stiffness k' (N/mm)", phi: 'loss angle φ (deg)', b: 'equivalent damping b (N·s/mm)',
};
const patterns = ['', '7 4', '2 3', '10 3 2 3'];
// The numbers the paper prints for its figures (GET /api/paper/figures), fetched once.
let paperNumbers;
const paperFigures = () => (paperNumbers ||= getJson('/api/paper/figures').then((r) => r.numbers, () => []));

// The paper's numbers of a figure as series beside the curves: a hollow diamond for a measured
// minimum or peak, a thin dotted line over its band for a mean level, in the colour of the
// chosen sample of that kind (only for kinds on the plot).
function paperSeries(numbers, figureId, chosen) {
  const out = [];
  for (const n of numbers.filter((x) => x.figure === figureId && x.property === 'K')) {
    const i = chosen.findIndex((s) => s.kind === n.kind);
    if (i < 0) continue;
    const color = palette[i % palette.length];
    const value = `${n.modulus_n_per_mm} N/mm`;
    if (n.frequency_hz !== undefined) {
      out.push({ label: `paper: ${n.label}, ${value} at ${n.frequency_hz} Hz`, color, points: [[n.frequency_hz, n.modulus_n_per_mm]], line: false, paper: true });
    } else {
      out.push({ label: `paper: ${n.label}, ${value}`, color, points: [[n.from_hz, n.modulus_n_per_mm], [n.to_hz, n.modulus_n_per_mm]], dash: '2 4', width: 1.5, paper: true });
    }
  }
  return out;
}
const amplitudeKey = (a) => Number(a.toPrecision(6));

export function compareView(samples, { figure: initialFigure = '5' } = {}) {
  const usable = samples.filter((s) => s.run_count > 0);
  const state = { figure: initialFigure, property: 'K', log: true, selected: new Set(), amplitudes: new Set([0.1, 1]) };
  const cache = new Map();
  const panelId = uid('compare-panel');
  const chartHolder = h('div', { role: 'tabpanel', id: panelId, class: 'compare-chart' });
  const amplitudeBox = h('fieldset', { class: 'amplitudes' }, h('legend', {}, 'Amplitudes'));
  const sampleBox = h('fieldset', { class: 'sample-picks' }, h('legend', {}, 'Samples'),
    usable.map((s) => {
      const id = `cmp-${s.id}`;
      return h('div', { class: 'check' }, h('input', {
        type: 'checkbox', id, value: String(s.id),
        onchange: (e) => { if (e.target.checked) state.selected.add(s.id); else state.selected.delete(s.id); setFigure(null); draw(); },
      }), h('label', { for: id }, s.name));
    }));
  const figureButtons = figures.map((f) => h('button', {
    type: 'button', class: 'figure-choice', 'aria-pressed': 'false', dataset: { figure: f.id },
    onclick: () => { choose(f.id); draw(); },
  }, f.title));
  const tabs = tabList(properties.map((p) => ({ id: p.id, label: p.label, title: p.name })), {
    label: 'property', selected: state.property, controls: panelId,
    onSelect: (id) => { state.property = id; draw(); },
  });
  const log = h('input', { type: 'checkbox', checked: true, onchange: (e) => { state.log = e.target.checked; draw(); } });

  function setFigure(id) {
    state.figure = id;
    for (const b of figureButtons) b.setAttribute('aria-pressed', String(b.dataset.figure === id));
  }

  function choose(id) {
    setFigure(id);
    const figure = figures.find((f) => f.id === id);
    state.selected = new Set(figureSamples(figure, usable).map((s) => s.id));
    for (const box of sampleBox.querySelectorAll('input')) box.checked = state.selected.has(Number(box.value));
  }

  async function points(id) {
    if (!cache.has(id)) cache.set(id, getJson(`/api/samples/${id}/frf`).then((r) => r.points));
    return cache.get(id);
  }

  function amplitudeChoices(all) {
    const present = [...new Set(all.flat().map((p) => amplitudeKey(p.amplitude_mm)))].sort((a, b) => a - b);
    fill(amplitudeBox, h('legend', {}, 'Amplitudes'), present.map((a) => {
      const id = `cmp-amp-${String(a).replace('.', '_')}`;
      return h('span', { class: 'check' }, h('input', {
        type: 'checkbox', id, checked: state.amplitudes.has(a),
        onchange: (e) => { if (e.target.checked) state.amplitudes.add(a); else state.amplitudes.delete(a); draw(); },
      }), h('label', { for: id }, `${a} mm`));
    }));
  }

  let drawing = 0;
  async function draw() {
    const request = ++drawing;
    const chosen = usable.filter((s) => state.selected.has(s.id));
    chartHolder.setAttribute('aria-labelledby', `${panelId}-tab-${state.property}`);
    if (!chosen.length) {
      chartHolder.replaceChildren(h('p', { class: 'muted' }, 'Choose a figure or some samples.'));
      return;
    }
    let all, numbers;
    try {
      [all, numbers] = await Promise.all([Promise.all(chosen.map((s) => points(s.id))), paperFigures()]);
    } catch (error) {
      chartHolder.replaceChildren(h('p', { class: 'error' }, error.message));
      return;
    }
    if (request !== drawing) return;
    amplitudeChoices(all);
    const amplitudes = [...state.amplitudes].sort((a, b) => a - b);
    const series = [];
    chosen.forEach((s, i) => {
      amplitudes.forEach((a, j) => {
        const curve = all[i].filter((p) => amplitudeKey(p.amplitude_mm) === a)
          .sort((x, y) => x.frequency_hz - y.frequency_hz).map((p) => [p.frequency_hz, p[column[state.property]]]);
        if (curve.length) {
          series.push({ label: `${s.name} · ${a} mm`, color: palette[i % palette.length], points: curve, markers: true, dash: patterns[j % patterns.length] });
        }
      });
    });
    const figure = figures.find((f) => f.id === state.figure);
    if (figure && series.length && state.property === 'K') series.push(...paperSeries(numbers, figure.id, chosen));
    const p = property(state.property);
    chartHolder.replaceChildren(series.length
      ? chartFigure({ title: figure ? figure.title : 'comparison', xLabel: 'frequency (Hz)', yLabel: axis[state.property], logX: state.log, series, width: 1000, height: 560 },
        { unit: p.unit, yName: p.label, name: () => `hem-compare-${figure ? `fig${figure.id}` : 'samples'}-${state.property}` })
      : h('p', { class: 'muted' }, 'No points at the chosen amplitudes.'));
  }

  choose(initialFigure);
  draw();
  return h('section', { class: 'view compare-view', 'aria-labelledby': 'compare-title' },
    h('div', { class: 'view-head' }, h('h2', { id: 'compare-title', tabindex: '-1' }, 'Compare samples')),
    h('div', { class: 'figure-choices', role: 'group', 'aria-label': 'the paper\'s figures' }, figureButtons),
    h('div', { class: 'compare-grid' },
      h('div', { class: 'compare-main' },
        h('div', { class: 'toolbar' }, tabs.element, h('label', { class: 'check' }, log, ' log frequency')),
        chartHolder, amplitudeBox),
      sampleBox));
}

// A diagnosis report (REPORT of the diagnosis job): the named cause, the gain, what the model
// gets wrong (F1, F2, ...), the ranking of the candidate effects, the measured curves against the
// paper's model (before) and the extended model (after), and their residuals; the findings'
// bands shaded and the flagged dwells crossed on the plots (diagnosis-marks.js).

import { getJson, getText } from './api.js';
import { chartFigure } from './chart-figure.js';
import { fill, h, table, uid } from './dom.js';
import { csvButton, svgButton } from './export.js';
import { short, sig, slug, withUncertainty } from './format.js';
import { findingLabel, findingSpans, flaggedMarks, flagsByPoint } from './diagnosis-marks.js';
import { effectLink } from './effects.js';
import { inlineSvg } from './inline-svg.js';
import { magnitudeQuantity, quantityText, quantityValue } from './quantity.js';
import { palette } from './svg-chart.js';
import { tabList } from './tabs.js';

const propertyNames = { k: ['in-phase stiffness k (N/mm)', 'k'], k2: ["out-of-phase stiffness k' (N/mm)", "k'"] };

// The effect's own parameters as its fit found them, in display units: "mr = 39.99 ± 0.05 g"
// (the report's fitted values named effect.key, SI; the paper's parameters, refitted with each,
// are left out), else the effect's entry of the fitted hem-params.
function fittedText(r) {
  const prefix = `${r.effect}.`;
  const own = Object.entries(r.fitted || {}).filter(([key]) => key.startsWith(prefix));
  if (own.length) {
    return own.map(([key, f]) => quantityText(key, f.value, f.uncertainty ?? NaN)).join('; ');
  }
  const entry = r.params && r.params.effects && r.params.effects[r.effect];
  return entry ? JSON.stringify(entry) : '';
}

const text = (item) => (typeof item === 'string' ? item : item && item.text) || '';

function headline(report) {
  if (report.cause === 'none') {
    // "Within the noise" only where the server says so (reduced chi-square in its 99 % band).
    return h('p', { class: 'cause none', 'data-cause': 'none' }, report.within_noise === false
      ? 'No cause named: an unexplained misfit beyond the noise, not attributable to an effect of the catalogue.'
      : 'No cause named: the paper\'s model explains the data within the measurement noise.');
  }
  const others = (report.causes || []).filter((c) => c !== report.cause);
  return h('p', { class: 'cause', 'data-cause': report.cause }, 'Cause: ',
    effectLink(report.cause, { strong: true }), ' ', h('code', {}, report.cause),
    others.length ? [' together with ', others.map((c, i) => [i ? ', ' : '', effectLink(c, { strong: true }), ' ', h('code', {}, c)])] : null);
}

function gainLine(report) {
  const b = report.baseline || {}, e = report.extended || {};
  return h('p', { class: 'gain' },
    h('span', { class: 'gain-value' }, `gain ×${sig(report.gain, 3)}`),
    ` held-out RMS (in units of the measurement's σ): paper's model ${sig(b.heldout_rms, 3)} → extended model ${sig(e.heldout_rms, 3)}`);
}

// The smallest size of an effect these data would have named (the report's detection_limits,
// in the size's SI units), in its display unit: "mr > 0.29 g", "V0 < 4700 cm³".
function limitText(limit) {
  if (!limit) return '—';
  if (limit.named_at_every_realistic_size) return 'any realistic size';
  if (limit.limit === null || limit.limit === undefined) return limit.text.includes('not visible') ? 'not visible' : '—';
  const q = magnitudeQuantity(limit.effect);
  const value = q ? quantityValue(q, limit.limit, undefined, 2) : sig(limit.limit, 2);
  return `${q ? q.label : limit.magnitude_name} ${limit.decreasing ? '<' : '>'} ${value}`;
}

function rankingTable(report) {
  const limits = new Map((report.detection_limits || []).map((d) => [d.effect, d]));
  const rows = (report.ranking || []).map((r) => [
    // The note on demand (it was a paragraph inline, and made the table wider than its card).
    h('span', { title: r.effect }, effectLink(r.effect),
      r.note ? h('details', { class: 'note' }, h('summary', {}, 'why'), r.note) : null),
    sig(r.heldout_rms, 3), sig(r.gain, 3),
    r.significant ? 'yes' : 'no', r.identifiable === false ? 'no' : 'yes',
    h('span', { class: 'params' }, fittedText(r)),
    h('span', { class: 'limit', title: limits.get(r.effect)?.text || '' }, limitText(limits.get(r.effect))),
  ]);
  return table(['effect', 'held-out RMS (σ)', 'gain', 'significant', 'identifiable', 'its fitted parameters',
    'named in these data above'], rows, { className: 'numeric ranking' });
}

// Before/after and residual charts of one property, from the report's series; flags: the
// sample's flagged dwells (flagsByPoint).
function charts(report, prop, sampleName, flags) {
  const series = (report.series || []).filter((s) => s.property === prop);
  const spans = findingSpans(report.findings, prop, series.map((s) => s.amplitude_mm));
  const measuredMarks = series.flatMap((s) => flaggedMarks(s, flags, (j) => s.measured[j]));
  const residualMarks = series.flatMap((s) => flaggedMarks(s, flags, (j) => s.measured[j] - s.baseline[j]));
  const [yLabel, symbol] = propertyNames[prop];
  const curves = [], residuals = [];
  series.forEach((s, i) => {
    const colour = palette[i % palette.length];
    const amplitude = `${short(s.amplitude_mm, 3)} mm`;
    const zip = (ys) => s.frequency_hz.map((f, j) => [f, ys[j]]);
    curves.push({ label: `${amplitude}`, color: colour, points: zip(s.measured), markers: true, line: false });
    curves.push({ label: `${amplitude} paper's model`, color: colour, points: zip(s.baseline), dashed: true, legend: false });
    curves.push({ label: `${amplitude} extended model`, color: colour, points: zip(s.extended), legend: false });
    residuals.push({ label: `${amplitude} paper's model`, color: colour, points: s.frequency_hz.map((f, j) => [f, s.measured[j] - s.baseline[j]]), dashed: true, legend: false });
    residuals.push({ label: `${amplitude} extended`, color: colour, points: s.frequency_hz.map((f, j) => [f, s.measured[j] - s.extended[j]]), markers: true });
  });
  const key = [
    { label: "dashed: paper's model", color: '#555555', points: [], dashed: true },
    { label: 'solid: extended model', color: '#555555', points: [] },
  ];
  // A logarithmic frequency axis when the band spans more than a decade and a bit (Table 3: 2-200 Hz).
  const frequencies = series.flatMap((s) => s.frequency_hz).filter((f) => f > 0);
  const logX = frequencies.length > 0 && Math.max(...frequencies) / Math.min(...frequencies) > 20;
  const name = (what) => () => `${slug(sampleName)}-diagnosis-${prop}-${what}`;
  return [
    chartFigure({ title: `${symbol}: measured, paper's model, extended model`, xLabel: 'frequency (Hz)', yLabel, logX, series: [...curves, ...key], spans, marks: measuredMarks },
      { unit: 'N/mm', yName: symbol, name: name('before-after') }),
    chartFigure({ title: `${symbol}: residual (measured − model)`, xLabel: 'frequency (Hz)', yLabel: `residual of ${symbol} (N/mm)`, logX, zeroLine: true, series: [...residuals, key[0]], spans, marks: residualMarks },
      { unit: 'N/mm', yName: `${symbol} residual`, name: name('residual') }),
  ];
}

// The server's before/after residual plot of a stored diagnosis.
function serverPlot(diagnosisId, prop, sampleName) {
  const holder = h('div', { class: 'chart' }, h('p', { class: 'muted' }, 'Loading the residual plot…'));
  getText(`/api/diagnoses/${diagnosisId}/plots/${prop}.svg`).then((text) => {
    holder.replaceChildren(
      h('div', { class: 'toolbar end' }, svgButton(() => text, () => `${slug(sampleName)}-diagnosis-${diagnosisId}-${prop}`)),
      h('figure', { class: 'plot-figure' }, inlineSvg(text)));
  }).catch((error) => holder.replaceChildren(h('p', { class: 'error' }, `No residual plot: ${error.message}`)));
  return holder;
}

export function diagnosisReport(report, { sample, diagnosisId, adopt }) {
  const props = ['k', 'k2'].filter((p) => (report.series || []).some((s) => s.property === p));
  const panelId = uid('diagnosis-panel');
  const panel = h('div', { role: 'tabpanel', id: panelId, class: 'chart-grid' });
  let flags = new Map(), shown = null;
  const show = (prop) => {
    shown = prop;
    panel.setAttribute('aria-labelledby', `${panelId}-tab-${prop}`);
    fill(panel, ...charts(report, prop, sample.name, flags),
      diagnosisId !== undefined && diagnosisId !== null ? serverPlot(diagnosisId, prop, sample.name) : null);
  };
  // The flagged dwells come with the sample's points: the charts are drawn again with them.
  if (props.length && sample.id !== undefined) {
    getJson(`/api/samples/${sample.id}/frf`).then(({ points }) => {
      flags = flagsByPoint(points);
      if (flags.size && shown) show(shown);
    }).catch(() => {});  // the charts stay without the crosses
  }
  const tabs = props.length ? tabList(props.map((p) => ({ id: p, label: propertyNames[p][1] })),
    { label: 'property of the diagnosis plots', selected: props[0], controls: panelId, onSelect: show }) : null;
  const ranking = rankingTable(report);
  const element = h('div', { class: 'report', 'data-testid': 'diagnosis-report' },
    headline(report), gainLine(report),
    report.summary ? h('p', { class: 'summary' }, report.summary) : null,
    (report.findings || []).length ? [h('h4', {}, 'What the model gets wrong'),
      h('ul', { class: 'findings' }, report.findings.map((f, i) => h('li', {},
        h('span', { class: 'finding-label' }, findingLabel(i)), ' ', text(f))))] : null,
    (report.notes || []).length ? [h('h4', {}, 'Notes'),
      h('ul', { class: 'findings' }, report.notes.map((n) => h('li', {}, text(n))))] : null,
    adopt,
    h('div', { class: 'card-head' }, h('h4', {}, 'Candidate effects, best first'),
      csvButton(() => ranking, () => `${slug(sample.name)}-diagnosis-ranking`)),
    h('div', { class: 'table-wrap' }, ranking),
    props.length ? [h('h4', {}, 'Before and after'), tabs.element, panel] : null);
  if (props.length) show(props[0]);
  return element;
}

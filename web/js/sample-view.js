// A sample's page: its five properties as plots, the fixed points, the runs and the upload, the
// identification and the diagnosis; its printable report in a new tab.

import { getJson } from './api.js';
import { diagnosisCard } from './diagnosis.js';
import { h } from './dom.js';
import { fixedPointsCard } from './fixed-points.js';
import { kindLabel } from './format.js';
import { identificationCard } from './identification.js';
import { propertyPlot } from './property-plot.js';
import { rubberPartsPicker } from './rubber-parts.js';
import { rubberPicker } from './rubber-picker.js';
import { trackPicker } from './track-picker.js';
import { runsCard } from './runs-card.js';
import { uploadZone } from './upload.js';

const geometryText = (g) => [
  g.Ai_m2 !== undefined ? `Ai ${(g.Ai_m2 * 1e6).toFixed(2)} mm²` : null,
  g.li_m !== undefined ? `li ${(g.li_m * 1e3).toFixed(2)} mm` : null,
  g.di_m !== undefined ? `di ${(g.di_m * 1e3).toFixed(2)} mm` : null,
  g.rho_kg_per_m3 !== undefined ? `ρ ${g.rho_kg_per_m3} kg/m³` : null,
  g.mu_pa_s !== undefined ? `μ ${g.mu_pa_s} Pa·s` : null,
].filter(Boolean).join(', ');

// The samples the pickers offer (a main rubber, an inertia track): the 100 most recently changed
// of each kind that have runs, not the whole store; in id order, so that the default (the first)
// is the oldest of them, as when the pickers listed every sample.
async function pickerCandidates() {
  const of = async (kind) =>
    (await getJson(`/api/samples?kind=${kind}&min_runs=1&sort=-changed&limit=100`)).samples;
  return (await Promise.all([of('rubber'), of('inertia_track')])).flat().sort((a, b) => a.id - b.id);
}

// reload(): re-reads the sample after an upload.
export async function sampleView(id, { reload }) {
  const [sample, samples] = await Promise.all([getJson(`/api/samples/${id}`), pickerCandidates()]);
  const head = h('div', { class: 'view-head' },
    h('div', { class: 'view-title' },
      h('p', { class: 'crumbs' }, h('a', { href: '#/' }, 'Samples'), ' / ', `#${sample.id}`),
      h('h2', { tabindex: '-1', id: 'sample-title' }, sample.name),
      h('p', { class: 'meta' }, `${kindLabel(sample.kind)} · ${sample.runs_total} run${sample.runs_total === 1 ? '' : 's'}`
        + `${geometryText(sample.geometry) ? ` · ${geometryText(sample.geometry)}` : ''}`),
      sample.notes ? h('p', { class: 'muted' }, sample.notes) : null),
    // The server's report (GET /api/samples/{id}/report.html): one page the browser prints to PDF.
    h('div', { class: 'actions report-actions' }, h('a', {
      class: 'button report-link', href: `/api/samples/${sample.id}/report.html`, target: '_blank', rel: 'noopener',
      title: 'The sample\'s report: curves, fixed points, identification, diagnosis and the data\'s provenance, to print or save as PDF',
    }, 'Report')));
  const upload = uploadZone(sample, { onUploaded: reload });
  if (!sample.runs.length) {
    return h('section', { class: 'view' }, head,
      h('p', { class: 'muted' }, 'No runs yet: upload the sample\'s measurements to see its plots.'), upload);
  }
  const plot = propertyPlot(sample);
  const rubber = rubberPicker(samples, sample);
  const refresh = () => plot.refresh();
  return h('section', { class: 'view sample-view', 'data-sample-id': String(sample.id) }, head,
    h('div', { class: 'sample-grid' },
      h('div', { class: 'main-column' }, plot.element, runsCard(sample)),
      h('div', { class: 'side' }, fixedPointsCard(sample), upload)),
    identificationCard(sample, rubber, trackPicker(samples, sample), { onModelChanged: refresh }).element,
    diagnosisCard(sample, rubberPartsPicker(samples, sample), { onModelChanged: refresh }).element);
}

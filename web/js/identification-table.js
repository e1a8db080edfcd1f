// The identification of one sample (POST /api/samples/{id}/identify) as a table: the paper's
// PIM, the PIM corrected for its k∞ bias, the global fit, and the values hem reports (the best
// of those), each ± one standard deviation, in the units engineers read.

import { h, table } from './dom.js';
import { sig, withUncertainty } from './format.js';
import { quantity, quantityNumber, unitLabel } from './quantity.js';

// The stable fields of the identification (docs/formats.md), labels and units from the server's
// catalogue (quantity.js): read when a table is made, after the catalogue has loaded.
const stableKeys = ['fn_hz', 'Ku_n_per_m5', 'Ap_m2', 'kr_n_per_m', 'br_ns_per_m', 'k_inf_n_per_m', 'Df', 'li_equivalent_m'];
const stableRows = () => stableKeys.map((key) => ({ key, quantity: quantity(key) }));

const sourceNames = {
  pim: "paper's PIM", pim_corrected: 'PIM, bias-corrected', global_fit: 'global fit', decoupler_fit: 'decoupler fit', type1: 'type 1 mount',
};

const kInf = (p) => (p && p.kr_n_per_m !== undefined && p.Ap_m2 !== undefined && p.Ku_n_per_m5 !== undefined
  ? p.kr_n_per_m + p.Ap_m2 * p.Ap_m2 * p.Ku_n_per_m5 : undefined);

// Each column: key -> [value, sigma] in SI.
function columns(result) {
  const pim = result.pim, corrected = result.pim_corrected, fit = result.global_fit;
  const pu = pim.uncertainty || {};
  const pimColumn = {
    fn_hz: [pim.fn_hz, pu.fn_hz], Ku_n_per_m5: [pim.Ku_n_per_m5, pu.Ku_n_per_m5],
    Ap_m2: [pim.Ap_m2, pu.Ap_m2], kr_n_per_m: [pim.params.kr_n_per_m], br_ns_per_m: [pim.params.br_ns_per_m],
    k_inf_n_per_m: [pim.k_inf_n_per_m, pu.k_inf_n_per_m], Df: [pim.Df, pu.Df],
    li_equivalent_m: [pim.li_equivalent_m, pu.li_equivalent_m],
  };
  // fn inside the band the PIM reads k∞ from: its Ap and Df are not numbers to read (the server
  // gives none), and the cell says so.
  if (pim.untrusted_reason) {
    for (const key of ['Ap_m2', 'Df']) pimColumn[key] = { untrusted: pim.untrusted_reason };
  }
  const cu = corrected.uncertainty || {};
  const correctedColumn = {
    ...pimColumn,
    Ap_m2: [corrected.Ap_m2, cu.Ap_m2], Df: [corrected.Df, cu.Df],
    kr_n_per_m: [corrected.params.kr_n_per_m], br_ns_per_m: [corrected.params.br_ns_per_m],
    k_inf_n_per_m: [kInf(corrected.params)],
  };
  let fitColumn = null;
  if (fit) {
    const merged = { ...pim.params, ...fit.params };
    const fu = fit.uncertainty || {};
    fitColumn = { fn_hz: [fit.fn_hz], k_inf_n_per_m: [kInf(merged)] };
    for (const key of ['Ku_n_per_m5', 'Ap_m2', 'kr_n_per_m', 'br_ns_per_m', 'Df']) {
      fitColumn[key] = key in fit.params ? [fit.params[key], fu[key]] : [merged[key], undefined, 'held'];
    }
    fitColumn.li_equivalent_m = 'li_m' in fit.params ? [fit.params.li_m, fu.li_m] : [merged.li_m, undefined, 'held'];
  }
  const ru = result.uncertainty || {};
  const reported = Object.fromEntries(stableKeys.map((key) => [key, [result[key], ru[key]]]));
  return { pimColumn, correctedColumn, fitColumn, reported };
}

function cell(entry, row) {
  if (entry && entry.untrusted) return h('span', { class: 'untrusted', title: entry.untrusted }, 'not trusted: see below');
  if (!entry || entry[0] === undefined || entry[0] === null) return '–';
  const [value, sigma, held] = entry;
  const text = quantityNumber(row.quantity, value, sigma === undefined || sigma === null ? NaN : sigma, 5);
  return held ? h('span', { title: 'held fixed in the fit' }, `${text} (held)`) : text;
}

export function identificationTable(result) {
  const { pimColumn, correctedColumn, fitColumn, reported } = columns(result);
  const heads = ['parameter', 'unit', sourceNames.pim, sourceNames.pim_corrected];
  if (fitColumn) heads.push(sourceNames.global_fit);
  heads.push(`reported (${sourceNames[result.source] || result.source})`);
  const body = stableRows().map((row) => {
    const cells = [row.quantity ? row.quantity.label : row.key, unitLabel(row.quantity), cell(pimColumn[row.key], row),
      cell(correctedColumn[row.key], row)];
    if (fitColumn) cells.push(cell(fitColumn[row.key], row));
    cells.push(h('strong', {}, cell(reported[row.key], row)));
    return cells;
  });
  return table(heads, body, { className: 'numeric identification' });
}

// The sentences under the table: the PIM's bias, Q, P, where kr and br came from, the fit.
export function identificationNotes(result) {
  const notes = [];
  if (result.pim && result.pim.untrusted_reason) notes.push(`The paper's PIM is not trusted here: ${result.pim.untrusted_reason}.`);
  const q = result.fixed_point_Q;
  if (q) {
    notes.push(`Q at ${withUncertainty(q.frequency_hz, q.frequency_uncertainty_hz)} Hz with k = ${sig(q.k_n_per_m / 1e3, 5)} N/mm gives fn (Eq. 37).`);
  }
  if (Number.isFinite(result.k_inf_bias_n_per_m)) {
    notes.push(`The PIM's bias: the paper takes k∞ as the high-band mean of k, which sits ${sig(result.k_inf_bias_n_per_m / 1e3, 3)} N/mm above kr + Ap²Ku (Eq. 30); the corrected PIM removes it, which lowers Ap and Df.`);
  }
  if (result.Ap_m2_from_PQ) {
    notes.push(`Ap from the fixed points P (${sig(result.fixed_point_P_hz, 4)} Hz) and Q: ${sig(result.Ap_m2_from_PQ * 1e6, 5)} mm².`);
  }
  notes.push(`kr from ${result.kr_source === 'rubber' ? 'the main-rubber sample' : result.kr_source}, br from ${result.br_source === 'rubber' ? 'the main-rubber sample' : result.br_source}.`);
  const fit = result.global_fit;
  if (fit) {
    notes.push(`Global fit: ${fit.termination.toLowerCase()} after ${fit.iterations} iterations, χ²/dof = ${sig(fit.reduced_chi2, 3)} (${fit.degrees_of_freedom} degrees of freedom)${fit.usable ? '' : '; not usable'}${fit.covariance_ok ? '' : '; no covariance'}.`);
    if (fit.reduced_chi2 > 3) {
      notes.push('χ²/dof well above 1: the equivalent-linear model misses more than the noise, so the fit\'s σ understate the error; run a diagnosis to see what it misses.');
    }
  }
  return h('ul', { class: 'notes' }, notes.map((n) => h('li', {}, n)));
}

// The decoupler membrane of a type 2 or 3 sample (the `decoupler` section), fitted on the type 1
// parameters: each value ± σ, and whether the data determine it. Units from the catalogue: the
// membrane's are the decoupler effect's parameters, the sample's own the base parameters.
const membraneRows = [
  { key: 'Ad_m2', label: 'Ad (membrane area)' },
  { key: 'ld_m', label: 'ld (fluid length)' },
  { key: 'gap_m', label: 'h (half-gap)' },
  { key: 'kd_n_per_m', label: 'kd (membrane)' },
  { key: 'kc_n_per_m', label: 'kc (cage)' },
  { key: 'xi', label: 'ξ (loss)' },
  { key: 'cb_m_per_n', label: 'cb (membrane compliance)' },
  { key: 'mm_kg', label: 'mm (membrane mass)' },
  { key: 'cf_ns_per_m', label: 'cf (loss in the holes)' },
  { key: 'cm_ns_per_m', label: 'cm (membrane loss)' },
  { key: 'kr_n_per_m', label: 'kr (this sample)', base: true },
  { key: 'Ap_m2', label: 'Ap (this sample)', base: true },
  { key: 'Ku_n_per_m5', label: 'Ku (this sample)', base: true },
  { key: 'Df', label: 'Df (this sample)', base: true },
];

const type1Sources = { type1_params: 'the given type 1 parameters', track_sample: 'the type 1 (track) sample', this_sample: "this sample's own identification" };

export function decouplerTable(result) {
  const d = result.decoupler;
  if (!d) return null;
  const body = membraneRows.filter((row) => d.parameters[row.key]).map((row) => {
    const p = d.parameters[row.key];
    const q = quantity(row.base ? row.key : `decoupler.${row.key}`);
    const status = !p.fitted ? 'held' : p.determined ? 'determined' : 'not determined';
    return [row.label, unitLabel(q), quantityNumber(q, p.value, p.uncertainty === null ? NaN : p.uncertainty, 5),
      h('span', { title: p.note || '' }, status)];
  });
  const caption = `Decoupler: χ²/dof ${sig(d.reduced_chi2, 3)} with the membrane, ${sig(d.type1_reduced_chi2, 3)} with the type 1 model alone; membrane resonance ${sig(d.membrane_resonance_hz, 4)} Hz; on ${type1Sources[d.type1_source] || d.type1_source}.`;
  const notes = d.parameters ? Object.values(d.parameters).filter((p) => p.note).map((p) => p.note) : [];
  // The nuisances tried with the membrane: those kept say what they amount to.
  const nuisances = (d.nuisances || []).map((n) => `${n.kept ? 'Fitted with it' : 'Tried'}: ${n.id.replaceAll('_', ' ')}, ${n.note}.`);
  return h('div', { class: 'decoupler' }, [
    h('h4', {}, 'Decoupler membrane'),
    table(['parameter', 'unit', 'value', 'by the data'], body, { className: 'numeric decoupler' }),
    h('ul', { class: 'notes' }, [caption, ...new Set(notes), ...nuisances].map((n) => h('li', {}, n))),
  ]);
}

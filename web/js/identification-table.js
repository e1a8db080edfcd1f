// The identification of one sample (POST /api/samples/{id}/identify) as a table: the paper's
// PIM, the PIM corrected for its k∞ bias, the global fit, and the values hem reports (the best
// of those), each ± one standard deviation, in the units engineers read.

import { h, table } from './dom.js';
import { sig, withUncertainty } from './format.js';

const rows = [
  { key: 'fn_hz', label: 'fn', unit: 'Hz', scale: 1 },
  { key: 'Ku_n_per_m5', label: 'Ku', unit: 'GN/m⁵', scale: 1e-9 },
  { key: 'Ap_m2', label: 'Ap', unit: 'mm²', scale: 1e6 },
  { key: 'kr_n_per_m', label: 'kr', unit: 'N/mm', scale: 1e-3 },
  { key: 'br_ns_per_m', label: 'br', unit: 'N·s/mm', scale: 1e-3 },
  { key: 'k_inf_n_per_m', label: 'k∞', unit: 'N/mm', scale: 1e-3 },
  { key: 'Df', label: 'Df', unit: '–', scale: 1 },
  { key: 'li_equivalent_m', label: 'li (equivalent)', unit: 'mm', scale: 1e3 },
];

const sourceNames = { pim: "paper's PIM", pim_corrected: 'PIM, bias-corrected', global_fit: 'global fit' };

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
  const reported = Object.fromEntries(rows.map((r) => [r.key, [result[r.key], ru[r.key]]]));
  return { pimColumn, correctedColumn, fitColumn, reported };
}

function cell(entry, row) {
  if (entry && entry.untrusted) return h('span', { class: 'untrusted', title: entry.untrusted }, 'not trusted: see below');
  if (!entry || entry[0] === undefined || entry[0] === null) return '–';
  const [value, sigma, held] = entry;
  const text = withUncertainty(value * row.scale, sigma === undefined ? NaN : sigma * row.scale);
  return held ? h('span', { title: 'held fixed in the fit' }, `${text} (held)`) : text;
}

export function identificationTable(result) {
  const { pimColumn, correctedColumn, fitColumn, reported } = columns(result);
  const heads = ['parameter', 'unit', sourceNames.pim, sourceNames.pim_corrected];
  if (fitColumn) heads.push(sourceNames.global_fit);
  heads.push(`reported (${sourceNames[result.source] || result.source})`);
  const body = rows.map((row) => {
    const cells = [row.label, row.unit, cell(pimColumn[row.key], row), cell(correctedColumn[row.key], row)];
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

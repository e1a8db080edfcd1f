// Numbers for people: significant digits, value ± uncertainty, dates, units.

// Numbers as core writes them for people (core/include/hem/model/display_quantity.hpp): no
// exponent from 1e-4 to below 1e9, a power of ten factored out beyond ("2.9 × 10⁻⁵").
const superscriptDigits = '⁰¹²³⁴⁵⁶⁷⁸⁹';
const superscript = (n) => (n < 0 ? '⁻' : '') + [...String(Math.abs(n))].map((d) => superscriptDigits[d]).join('');
// The decimal exponent of v once rounded to n significant digits (9.996 to three: 1).
const roundedExponent = (v, n) => Number(v.toExponential(n - 1).split('e')[1]);
const plainExponent = (e) => e >= -4 && e < 9;
// toFixed without the sign of a value that rounds to zero ("-0.00").
const fixed = (v, decimals) => {
  const s = v.toFixed(decimals);
  return /^-[0.]+$/.test(s) ? s.slice(1) : s;
};
const trimZeros = (s) => (s.includes('.') ? s.replace(/0+$/, '').replace(/\.$/, '') : s);

// v with n significant digits (trailing zeros kept: the digits are significant).
export function sig(v, n = 4) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  if (v === 0) return '0';
  const e = roundedExponent(v, n);
  if (!plainExponent(e)) return `${fixed(v / 10 ** e, n - 1)} × 10${superscript(e)}`;
  return e >= n ? fixed(Math.round(v / 10 ** (e - n + 1)) * 10 ** (e - n + 1), 0) : fixed(v, n - 1 - e);
}

// v with n significant digits and no trailing zeros, as core's display_number ("0.05", "4700").
export function displayNumber(v, n = 3) {
  if (v === null || v === undefined || Number.isNaN(v)) return '–';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '-∞';
  if (v === 0) return '0';
  const e = roundedExponent(v, n);
  if (!plainExponent(e)) return `${trimZeros(fixed(v / 10 ** e, n - 1))} × 10${superscript(e)}`;
  return e >= n ? fixed(Math.round(v / 10 ** (e - n + 1)) * 10 ** (e - n + 1), 0) : trimZeros(fixed(v, n - 1 - e));
}

// v with at most n significant digits and no trailing zeros ("50", "16.65"), for read-outs.
export function short(v, n = 4) {
  return Number.isFinite(v) ? String(Number(v.toPrecision(n))) : '–';
}

// "575.84 ± 0.20": the uncertainty to two significant digits and the value to the same place,
// as core writes it (beyond the ordinary sizes "(3.00 ± 0.10) × 10⁻⁸"); without a positive
// finite σ the value alone.
export function withUncertainty(value, sigma, factored = false) {
  if (!Number.isFinite(value)) return '–';
  if (!Number.isFinite(sigma) || sigma <= 0) return sig(value, 5);
  const sigmaExponent = roundedExponent(sigma, 2);
  const largest = Math.max(sigmaExponent, value === 0 ? sigmaExponent : roundedExponent(value, 15));
  if (!factored && (largest < -4 || largest >= 9 || 1 - sigmaExponent > 8)) {
    const power = 10 ** largest;
    return `(${withUncertainty(value / power, sigma / power, true)}) × 10${superscript(largest)}`;
  }
  const place = sigmaExponent - 1;  // of σ's second significant digit
  if (place < 0) return `${fixed(value, -place)} ± ${fixed(sigma, -place)}`;
  const unit = 10 ** place;
  return `${fixed(Math.round(value / unit) * unit, 0)} ± ${fixed(Math.round(sigma / unit) * unit, 0)}`;
}

export function percent(fraction, digits = 1) {
  return Number.isFinite(fraction) ? `${(fraction * 100).toFixed(digits)} %` : '–';
}

// "2026-12-12 11:57" (UTC, as the server stores it).
export function dateTime(iso) {
  return iso ? iso.replace('T', ' ').slice(0, 16) : '';
}

// The sample kinds of the paper's Table 2 (docs/formats.md).
export const kindLabels = {
  rubber: 'main rubber only',
  inertia_track: 'inertia track',
  orifice: 'orifice',
  orifice_plate: 'orifice + disturbing plate',
  track_decoupler: 'track + decoupler',
  track_decoupler_plate: 'track + decoupler + plate',
};

export const kindLabel = (kind) => kindLabels[kind] || kind;

// The five properties of Eq. 1, in the order the paper plots them.
export const properties = [
  { id: 'K', label: 'K', name: 'modulus K', unit: 'N/mm' },
  { id: 'k', label: 'k', name: 'in-phase k', unit: 'N/mm' },
  { id: 'k2', label: "k'", name: "out-of-phase k'", unit: 'N/mm' },
  { id: 'phi', label: 'φ', name: 'loss angle φ', unit: 'deg' },
  { id: 'b', label: 'b', name: 'damping b', unit: 'N·s/mm' },
];

export const property = (id) => properties.find((p) => p.id === id);

// A file name from free text.
export function slug(text) {
  return String(text).toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '') || 'hem';
}

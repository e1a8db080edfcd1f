// Numbers for people: significant digits, value ± uncertainty, dates, units.

// v with n significant digits, without an exponent for ordinary magnitudes.
export function sig(v, n = 4) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  if (v === 0) return '0';
  const magnitude = Math.floor(Math.log10(Math.abs(v)));
  if (magnitude >= 6 || magnitude < -4) return v.toExponential(n - 1);
  const decimals = Math.max(0, n - 1 - magnitude);
  return v.toFixed(Math.min(decimals, 10));
}

// v with at most n significant digits and no trailing zeros ("50", "16.65"), for read-outs.
export function short(v, n = 4) {
  return Number.isFinite(v) ? String(Number(v.toPrecision(n))) : '–';
}

// "575.84 ± 0.20": the uncertainty to two significant digits and the value to the same place.
export function withUncertainty(value, sigma) {
  if (!Number.isFinite(value)) return '–';
  if (!Number.isFinite(sigma) || sigma <= 0) return sig(value, 5);
  const place = Math.floor(Math.log10(sigma)) - 1;
  const decimals = Math.max(0, -place);
  if (decimals > 10) return `${sig(value, 5)} ± ${sig(sigma, 2)}`;
  const round = (x) => (place > 0 ? (Math.round(x / 10 ** place) * 10 ** place).toFixed(0) : x.toFixed(decimals));
  return `${round(value)} ± ${round(sigma)}`;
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

// Quantities as a person reads them: the symbol, and the SI value of the server's JSON in the
// unit engineers use, ± one standard deviation, from the server's catalogue (GET /api/effects:
// each effect parameter's and each effect size's units and display scale, and the base
// parameters' `quantities`). What core's texts and `hem identify` print
// (core/include/hem/model/display_quantity.hpp), so that the views read the same. The one place
// the dashboard turns fitted values and detection limits into display units.

import { baseQuantities, findEffect } from './effects.js';
import { displayNumber, withUncertainty } from './format.js';

const fromCatalogue = (q) => (q ? { label: q.label, unit: q.unit_display, unitSi: q.unit_si, scale: q.display_scale } : null);

// {label, unit, unitSi, scale} of a key: a base parameter ("kr_n_per_m"), a quantity the
// identification derives ("fn_hz"), or an effect's parameter as the fits name it
// ("entrained_air.V0_m3"); null for a key the catalogue does not know.
export function quantity(key) {
  const base = baseQuantities().find((q) => q.key === key);
  if (base) return fromCatalogue(base);
  const dot = key.indexOf('.');
  if (dot < 0) return null;
  const effect = findEffect(key.slice(0, dot));
  return fromCatalogue(effect && effect.parameters.find((p) => p.key === key.slice(dot + 1)));
}

// How an effect's size reads (a diagnosis's magnitude and detection limit).
export const magnitudeQuantity = (effectId) => fromCatalogue(findEffect(effectId)?.magnitude);

// The unit for a table's unit column ("–" for a pure number).
export const unitLabel = (q) => (!q || q.unit === '1' ? '–' : q.unit);

// The number in display units, ± σ where σ is a positive finite number ("0.26 ± 0.78"), else
// the value alone with `digits` significant digits.
export function quantityNumber(q, si, sigma, digits = 3) {
  if (!Number.isFinite(si)) return '–';
  const scale = q ? q.scale : 1;
  return Number.isFinite(sigma) && sigma > 0 ? withUncertainty(si / scale, sigma / scale) : displayNumber(si / scale, digits);
}

// "0.26 ± 0.78 GN/m⁵".
export function quantityValue(q, si, sigma, digits = 3) {
  const unit = unitLabel(q);
  return `${quantityNumber(q, si, sigma, digits)}${unit === '–' ? '' : ` ${unit}`}`;
}

// "Kl = 0.26 ± 0.78 GN/m⁵" of a key and its SI value (an unknown key as it is, in SI).
export function quantityText(key, si, sigma) {
  const q = quantity(key);
  return `${q ? q.label : key} = ${quantityValue(q, si, sigma)}`;
}

// The effects that the paper's model leaves out, as the server's catalogue gives them
// (GET /api/effects, the core's own catalogue, which `hem effects` and docs/effects.md show
// too): labels, text, each parameter with the unit an engineer types and its factor to the SI
// of hem-params, and the size a diagnosis reports (`magnitude`); with them the base
// parameters' display units (`quantities`). Loaded once at start; the forms, the help pages and
// quantity.js read it.

import { getJson } from './api.js';
import { h } from './dom.js';

let catalogue = [];
let quantities = [];

export async function loadEffects() {
  if (catalogue.length) return;
  const answer = await getJson('/api/effects');
  quantities = answer.quantities || [];
  catalogue = answer.effects.map((effect) => ({
    ...effect,
    params: effect.parameters.map((p) => ({
      key: p.key,
      element: p.element,
      label: p.optional ? `${p.label} (optional)` : p.label,
      unit: p.unit_display === '1' ? '–' : p.unit_display,
      scale: p.display_scale,
      value: p.optional ? '' : Number((p.default_si / p.display_scale).toPrecision(6)),
    })),
  }));
}

export const effects = () => catalogue;
export const baseQuantities = () => quantities;
export const findEffect = (id) => catalogue.find((e) => e.id === id);

export function effectLabel(id) {
  if (id === 'none') return 'none';
  const effect = findEffect(id);
  return effect ? effect.label : id;
}

export const effectHelpHref = (id) => `#/help/effects/${encodeURIComponent(id)}`;

// The effect's label as a link to its help page (a plain label for `none` or an unknown id).
export function effectLink(id, { strong = false } = {}) {
  const label = strong ? h('strong', {}, effectLabel(id)) : effectLabel(id);
  if (!findEffect(id)) return label;
  return h('a', { href: effectHelpHref(id), class: 'effect-link', 'data-effect-help': id }, label);
}

// The hem-params `effects` object of one effect from display values {paramIndex: number|''}.
export function effectParams(effect, values) {
  if (effect.params.some((p) => p.element !== undefined)) {
    const elements = [];
    effect.params.forEach((p, i) => {
      if (values[i] === '' || values[i] === undefined) return;
      while (elements.length <= p.element) elements.push({});
      elements[p.element][p.key] = values[i] * p.scale;
    });
    return { elements: elements.filter((e) => Object.keys(e).length) };
  }
  return Object.fromEntries(effect.params.map((p, i) => [p.key, values[i] * p.scale]));
}

// Display values of an effect's parameters from hem-params (to prefill the form from a preset).
export function displayValues(effect, params) {
  if (effect.params.some((p) => p.element !== undefined)) {
    return effect.params.map((p) => {
      const element = (params.elements || [])[p.element];
      return element && element[p.key] !== undefined ? element[p.key] / p.scale : '';
    });
  }
  return effect.params.map((p) => (params[p.key] !== undefined ? params[p.key] / p.scale : p.value));
}

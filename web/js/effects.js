// The effects of effects.md: what the paper's model leaves out. Labels and, for the rig form,
// each parameter in the units an engineer types with its factor to the SI of hem-params.

export const effects = [
  {
    id: 'rubber_viscoelasticity', label: 'rubber viscoelasticity',
    what: 'Maxwell elements in the main rubber: k keeps rising across the high band',
    params: [
      { key: 'k_n_per_m', element: 0, label: 'k₁', unit: 'N/mm', scale: 1e3, value: 40 },
      { key: 'tau_s', element: 0, label: 'τ₁', unit: 'ms', scale: 1e-3, value: 2 },
      { key: 'k_n_per_m', element: 1, label: 'k₂ (optional)', unit: 'N/mm', scale: 1e3, value: '' },
      { key: 'tau_s', element: 1, label: 'τ₂ (optional)', unit: 'ms', scale: 1e-3, value: '' },
    ],
  },
  {
    id: 'drive_point_mass', label: 'drive-point mass',
    what: 'an uncancelled mass at the top: high-band k falls ∝ f²',
    params: [{ key: 'mr_kg', label: 'mr', unit: 'kg', scale: 1, value: 0.05 }],
  },
  {
    id: 'lower_chamber_compliance', label: 'lower-chamber compliance',
    what: 'a stiff bellow, Kl > 0: low-band k above kr (visible only with the main rubber known)',
    params: [{ key: 'Kl_n_per_m5', label: 'Kl', unit: 'GN/m⁵', scale: 1e9, value: 2 }],
  },
  {
    id: 'turbulent_track_flow', label: 'turbulent track flow',
    what: 'friction beyond laminar: extra damping near fn at large amplitude',
    params: [{ key: 'scale', label: 'scale on Blasius', unit: '–', scale: 1, value: 1 }],
  },
  {
    id: 'chamber_wall_damping', label: 'chamber-wall damping',
    what: 'lossy chamber walls: high-band loss angle grows with f',
    params: [{ key: 'cu_pa_s_per_m3', label: 'cu', unit: 'MPa·s/m³', scale: 1e6, value: 6 }],
  },
  {
    id: 'decoupler', label: 'decoupler',
    what: 'a free membrane in a cage: dip and peak at 100-200 Hz at small amplitude',
    params: [
      { key: 'Ad_m2', label: 'Ad', unit: 'mm²', scale: 1e-6, value: 540.6 },
      { key: 'ld_m', label: 'ld', unit: 'mm', scale: 1e-3, value: 16.24 },
      { key: 'gap_m', label: 'half-gap', unit: 'mm', scale: 1e-3, value: 0.75 },
      { key: 'kd_n_per_m', label: 'kd', unit: 'N/mm', scale: 1e3, value: 3.691 },
      { key: 'kc_n_per_m', label: 'kc', unit: 'N/mm', scale: 1e3, value: 392.7 },
      { key: 'xi', label: 'ξ', unit: '–', scale: 1, value: 40 },
    ],
  },
  {
    id: 'entrained_air', label: 'entrained air',
    what: 'air in the upper chamber: fn and k∞ fall with amplitude, Q is no longer fixed',
    params: [{ key: 'V0_m3', label: 'V0', unit: 'cm³', scale: 1e-6, value: 30 }],
  },
  {
    id: 'force_sensor_lag', label: 'force-sensor lag',
    what: 'the force channel lags: loss angle lower by 360 f τ degrees',
    params: [{ key: 'tau_s', label: 'τ', unit: 'µs', scale: 1e-6, value: 100 }],
  },
];

export function effectLabel(id) {
  if (id === 'none') return 'none';
  const effect = effects.find((e) => e.id === id);
  return effect ? effect.label : id;
}

// The hem-params `effects` object of one effect from display values {paramIndex: number|''}.
export function effectParams(effect, values) {
  if (effect.id === 'rubber_viscoelasticity') {
    const elements = [{}, {}];
    effect.params.forEach((p, i) => {
      if (values[i] !== '' && values[i] !== undefined) elements[p.element][p.key] = values[i] * p.scale;
    });
    return { elements: elements.filter((e) => Object.keys(e).length) };
  }
  return Object.fromEntries(effect.params.map((p, i) => [p.key, values[i] * p.scale]));
}

// Display values of an effect's parameters from hem-params (to prefill the form from a preset).
export function displayValues(effect, params) {
  if (effect.id === 'rubber_viscoelasticity') {
    return effect.params.map((p) => {
      const element = (params.elements || [])[p.element];
      return element && element[p.key] !== undefined ? element[p.key] / p.scale : '';
    });
  }
  return effect.params.map((p) => (params[p.key] !== undefined ? params[p.key] / p.scale : p.value));
}

// The main-rubber-only sample whose kr and br the identification and the diagnosis use (the
// paper's method); "none" takes them from the sample itself.

import { h, uid } from './dom.js';

export function rubberPicker(samples, sample) {
  const id = uid('rubber');
  const rubbers = samples.filter((s) => s.kind === 'rubber' && s.id !== sample.id && s.run_count > 0);
  const select = h('select', { id },
    h('option', { value: '' }, 'none: kr, br from this sample'),
    rubbers.map((s) => h('option', { value: String(s.id) }, s.name)));
  if (rubbers.length) select.value = String(rubbers[0].id);
  const element = h('label', { class: 'field inline', for: id }, 'Main rubber for kr, br ', select);
  return {
    element,
    // {rubber_sample_id} or {} for request bodies
    body: () => (select.value ? { rubber_sample_id: Number(select.value) } : {}),
  };
}

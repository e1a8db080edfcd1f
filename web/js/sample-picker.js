// A choice of another stored sample of one kind (with runs) whose identified values a request
// takes, as {key: id} for its body; the first option takes nothing.

import { h, uid } from './dom.js';

export function samplePicker(samples, sample, { kind, label, none, key }) {
  const id = uid(kind);
  const others = samples.filter((s) => s.kind === kind && s.id !== sample.id && s.run_count > 0);
  const select = h('select', { id },
    h('option', { value: '' }, none),
    others.map((s) => h('option', { value: String(s.id) }, s.name)));
  if (others.length) select.value = String(others[0].id);
  const element = h('label', { class: 'field inline', for: id }, `${label} `, select);
  return { element, body: () => (select.value ? { [key]: Number(select.value) } : {}) };
}

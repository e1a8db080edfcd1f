// The rubber-only parts whose kr and br a diagnosis takes (the paper's method), one or several,
// and their part-to-part scatter: several parts give it from their spread (docs/diagnosis.md),
// or it is typed in. The first stored part is chosen by default, as the single picker did.

import { h, uid } from './dom.js';

// {element, body()}: body() is {} (this sample's own kr, br), {rubber_sample_id},
// {rubber_sample_ids} and, when typed, {part_scatter} (a fraction); it throws an Error naming
// the field for a scatter that is not a number from 0 to 50 %.
export function rubberPartsPicker(samples, sample) {
  const id = uid('rubber-parts');
  const candidates = samples.filter((s) => s.kind === 'rubber' && s.id !== sample.id && s.run_count > 0);
  const boxes = candidates.map((s, i) => h('input', {
    type: 'checkbox', id: `${id}-${s.id}`, value: String(s.id), checked: i === 0,
  }));
  const scatter = h('input', {
    type: 'number', id: `${id}-scatter`, min: '0', max: '50', step: '0.1', inputmode: 'decimal',
    placeholder: 'estimated', class: 'scatter',
  });
  const element = h('fieldset', { class: 'rubber-parts' },
    h('legend', {}, 'Rubber parts for kr, br'),
    candidates.length
      ? candidates.map((s, i) => h('label', { class: 'check', for: boxes[i].id }, boxes[i], ` ${s.name}`))
      : h('span', { class: 'muted' }, 'none stored: kr, br from this sample'),
    h('label', { class: 'field inline', for: scatter.id }, 'part-to-part scatter (%) ', scatter));

  function body() {
    const ids = boxes.filter((b) => b.checked).map((b) => Number(b.value));
    const out = ids.length === 1 ? { rubber_sample_id: ids[0] } : ids.length > 1 ? { rubber_sample_ids: ids } : {};
    const typed = scatter.value.trim();
    if (typed !== '') {
      const percent = Number(typed);
      if (!Number.isFinite(percent) || percent < 0 || percent > 50) {
        throw new Error(`part-to-part scatter: ${typed} is not a number from 0 to 50 %`);
      }
      out.part_scatter = percent / 100;
    }
    return out;
  }
  return { element, body };
}

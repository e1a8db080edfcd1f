// The virtual rig (POST /api/rig): a preset of the paper, effects hidden in it with their
// parameters, the test protocol, noise, scatter and seed; the run is stored as a new sample,
// whose page opens.

import { getJson, postJson } from './api.js';
import { h, uid } from './dom.js';
import { displayValues, effectHelpHref, effectParams, effects } from './effects.js';
import { kindLabel } from './format.js';

const round = (v) => (typeof v === 'number' ? Number(v.toPrecision(6)) : v);

function numberField(label, attributes, unit) {
  const id = attributes.id || uid('field');
  const input = h('input', { id, type: 'number', step: 'any', required: true, ...attributes });
  return { input, element: h('div', { class: 'field' }, h('label', { for: id }, label), h('span', { class: 'with-unit' }, input, unit ? h('span', { class: 'unit' }, unit) : null)) };
}

// One effect: a checkbox that enables its parameter inputs.
function effectFieldset(effect) {
  const check = h('input', { type: 'checkbox', id: uid('effect'), 'data-effect': effect.id });
  const inputs = effect.params.map((p) => numberField(p.label, {
    value: p.value, disabled: true, required: p.value !== '', 'data-param': `${effect.id}.${p.key}${p.element !== undefined ? p.element : ''}`,
  }, p.unit));
  check.addEventListener('change', () => { for (const f of inputs) f.input.disabled = !check.checked; });
  const element = h('fieldset', { class: 'effect' },
    h('legend', {}, check, h('label', { for: check.id }, ` ${effect.label}`), ' ', h('code', {}, effect.id)),
    h('p', { class: 'muted' }, effect.summary, ' · ', h('a', { href: effectHelpHref(effect.id), 'data-effect-help': effect.id }, 'help')),
    h('div', { class: 'field-row' }, inputs.map((f) => f.element)));
  return {
    element,
    set(params) {
      check.checked = Boolean(params);
      displayValues(effect, params || {}).forEach((v, i) => {
        inputs[i].input.value = params ? round(v) : effect.params[i].value;
        inputs[i].input.disabled = !check.checked;
      });
    },
    value: () => (check.checked
      ? effectParams(effect, inputs.map((f) => (f.input.value === '' ? '' : Number(f.input.value))))
      : null),
  };
}

export async function rigView({ onCreated }) {
  const { presets } = await getJson('/api/presets');
  const presetSelect = h('select', { id: 'rig-preset', required: true },
    presets.map((p) => h('option', { value: p.name }, `${p.name} (${kindLabel(p.kind)})`)));
  const description = h('p', { class: 'muted', id: 'rig-preset-description' });
  const name = h('input', { id: 'rig-name', type: 'text', required: true, autocomplete: 'off' });
  const protocol = h('select', { id: 'rig-protocol' },
    h('option', { value: 'paper-table3' }, 'paper Table 3 (Cases 1 and 2)'),
    h('option', { value: 'case1' }, 'Case 1: 2-50 Hz, 0.4-1 mm'),
    h('option', { value: 'case2' }, 'Case 2: 20-200 Hz, 0.05-0.1 mm'),
    h('option', { value: 'custom' }, 'custom grid'));
  const amplitudes = h('input', { id: 'rig-amplitudes', type: 'text', value: '0.1,1', 'aria-describedby': 'rig-custom-help' });
  const frequencies = h('input', { id: 'rig-frequencies', type: 'text', value: '5:100:5', 'aria-describedby': 'rig-custom-help' });
  const custom = h('div', { class: 'field-row', hidden: true },
    h('div', { class: 'field' }, h('label', { for: 'rig-amplitudes' }, 'amplitudes (mm)'), amplitudes),
    h('div', { class: 'field' }, h('label', { for: 'rig-frequencies' }, 'frequencies (Hz, LO:HI:STEP or a list)'), frequencies),
    h('p', { class: 'muted', id: 'rig-custom-help' }, 'At most 400 dwells.'));
  protocol.addEventListener('change', () => { custom.hidden = protocol.value !== 'custom'; });
  const noise = numberField('noise', { id: 'rig-noise', value: 1, min: 0, max: 20 }, '% of RMS');
  const scatter = numberField('sample scatter', { id: 'rig-scatter', value: 0, min: 0, max: 20 }, '%');
  const seed = numberField('seed', { id: 'rig-seed', value: 1, min: 0, step: 1 }, '');
  const effectSets = effects().map(effectFieldset);
  const error = h('div', { class: 'form-error', role: 'alert' });
  const submit = h('button', { type: 'submit', class: 'primary' }, 'Run the rig and store the sample');
  const busy = h('span', { class: 'status', role: 'status' });

  function presetChanged() {
    const preset = presets.find((p) => p.name === presetSelect.value);
    description.textContent = `${preset.description}${preset.fn_hz ? ` · fn ${preset.fn_hz.toFixed(2)} Hz` : ''}`;
    name.value = `rig ${preset.name}`;
    const own = (preset.params && preset.params.effects) || {};
    effects().forEach((e, i) => effectSets[i].set(own[e.id]));
  }
  presetSelect.addEventListener('change', presetChanged);
  presetChanged();

  const form = h('form', { class: 'rig-form', novalidate: true },
    h('div', { class: 'field-row' },
      h('div', { class: 'field wide' }, h('label', { for: 'rig-preset' }, 'preset (the paper\'s samples)'), presetSelect, description),
      h('div', { class: 'field wide' }, h('label', { for: 'rig-name' }, 'name of the new sample'), name)),
    h('div', { class: 'field-row' },
      h('div', { class: 'field' }, h('label', { for: 'rig-protocol' }, 'protocol'), protocol),
      noise.element, scatter.element, seed.element),
    custom,
    h('h3', {}, 'Effects hidden in the data'),
    h('p', { class: 'muted' }, 'What the paper\'s model leaves out (', h('a', { href: '#/help/effects' }, 'the effects, explained'), '). A preset\'s own effects (the decoupler) come checked.'),
    h('div', { class: 'effects' }, effectSets.map((e) => e.element)),
    error,
    h('div', { class: 'actions' }, submit, busy));

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    error.replaceChildren();
    const invalid = [...form.querySelectorAll('input:not(:disabled)')].find((i) => !i.checkValidity());
    if (invalid) {
      const label = form.querySelector(`label[for="${invalid.id}"]`);
      error.replaceChildren(h('p', {}, `${label ? label.textContent : invalid.id}: ${invalid.validationMessage}`));
      invalid.focus();
      return;
    }
    const body = {
      preset: presetSelect.value, name: name.value.trim(), protocol: protocol.value,
      noise: Number(noise.input.value) / 100, scatter: Number(scatter.input.value) / 100,
      seed: Number(seed.input.value),
    };
    if (protocol.value === 'custom') {
      body.amplitudes_mm = amplitudes.value.split(',').map(Number);
      body.freq_hz = frequencies.value.trim();
    }
    const chosen = Object.fromEntries(effects().map((e, i) => [e.id, effectSets[i].value()]).filter(([, v]) => v));
    if (Object.keys(chosen).length || (presets.find((p) => p.name === body.preset).params.effects)) body.effects = chosen;
    submit.disabled = true;
    busy.textContent = 'The rig is running…';
    try {
      const created = await postJson('/api/rig', body);
      busy.textContent = `Stored as sample ${created.sample.id}.`;
      onCreated(created.sample);
    } catch (failure) {
      busy.textContent = '';
      error.replaceChildren(h('p', {}, `Not created: ${failure.message}`));
    } finally {
      submit.disabled = false;
    }
  });

  return h('section', { class: 'view', 'aria-labelledby': 'rig-title' },
    h('div', { class: 'view-head' }, h('h2', { id: 'rig-title', tabindex: '-1' }, 'Virtual rig: a new sample')),
    h('p', { class: 'muted' }, 'The time-domain model of the paper with the chosen effects, tested like the paper\'s rig (sine dwells, 32 periods of 32 points), with transducer noise; stored as a new sample with its run.'),
    form);
}

// The identified inertia-track sample whose Ku and Ap an orifice sample takes (the paper's
// Section 4.3: an orifice's resonance sits inside the band the PIM reads k∞ from, so its own
// Ap and Df cannot be trusted), or the type 1 mount a decoupler sample's membrane is fitted on;
// "none" identifies the sample on its own.

import { h } from './dom.js';
import { samplePicker } from './sample-picker.js';

const takesTrack = (kind) => kind === 'orifice' || kind === 'orifice_plate';
const hasDecoupler = (kind) => kind === 'track_decoupler' || kind === 'track_decoupler_plate';

// {element, body()}: body() is {track_sample_id} or {} for request bodies; no element for the
// kinds that take no track.
export function trackPicker(samples, sample) {
  // A decoupler mount (the paper's types 2 and 3) sits on a type 1 mount of the same track,
  // rubber and chamber: its identified parameters carry the membrane's fit (the first
  // inertia-track sample by default: the demo's sample 1, the track of samples 3-6).
  if (hasDecoupler(sample.kind)) {
    return samplePicker(samples, sample, {
      kind: 'inertia_track', label: 'Type 1 mount under the decoupler', none: "none: this sample's own type 1 values", key: 'track_sample_id',
    });
  }
  if (!takesTrack(sample.kind)) return { element: null, body: () => ({}) };
  const picker = samplePicker(samples, sample, {
    kind: 'inertia_track', label: 'Inertia track for Ku, Ap', none: 'none: Ku, Ap from this sample', key: 'track_sample_id',
  });
  // The paper's way: the average over every inertia-track sample (its 38.6 GN/m⁵), the default.
  const tracks = samples.filter((s) => s.kind === 'inertia_track' && s.run_count > 0).map((s) => s.id);
  const select = picker.element.querySelector('select');
  if (tracks.length > 1) {
    select.prepend(h('option', { value: 'all' }, `all ${tracks.length} inertia-track samples (average)`));
    select.value = 'all';
  }
  return {
    element: picker.element,
    body: () => (select.value === 'all' ? { track_sample_ids: tracks } : picker.body()),
  };
}

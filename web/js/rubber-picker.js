// The main-rubber-only sample whose kr and br the identification and the diagnosis use (the
// paper's method); "none" takes them from the sample itself.

import { samplePicker } from './sample-picker.js';

// {element, body()}: body() is {rubber_sample_id} or {} for request bodies.
export const rubberPicker = (samples, sample) => samplePicker(samples, sample, {
  kind: 'rubber', label: 'Main rubber for kr, br', none: 'none: kr, br from this sample', key: 'rubber_sample_id',
});

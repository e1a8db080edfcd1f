// What a diagnosis's plots mark besides the curves, as the server's residual plots do
// (server/src/diagnosis_plot.cpp): every located finding of the property as a shaded band of its
// frequencies, labelled F1, F2, ... as the report lists the findings (a finding of one frequency
// as a line), and the dwells with quality flags as crosses. Any finding with lo_hz and hi_hz is
// drawn, whatever its kind, so that new kinds of located findings need no change here.

import { short } from './format.js';
import { palette } from './svg-chart.js';

export const findingLabel = (index) => `F${index + 1}`;

// Amplitude (mm) and frequency (Hz) on a micro-unit grid: a stored dwell and the diagnosis's
// point at its amplitude and frequency agree far closer than that.
const pointKey = (amplitudeMm, frequencyHz) => `${Math.round(amplitudeMm * 1e6)}:${Math.round(frequencyHz * 1e6)}`;

// amplitudes: the plot's amplitudes (mm), in palette order.
export function findingSpans(findings, prop, amplitudes) {
  const spans = [];
  (findings || []).forEach((f, i) => {
    if (!f || typeof f !== 'object' || (f.property !== undefined && f.property !== prop)) return;
    if (!Number.isFinite(f.lo_hz) || !Number.isFinite(f.hi_hz)) return;
    const amplitude = Number.isFinite(f.amplitude_mm) ? f.amplitude_mm : null;
    const k = amplitude === null ? -1 : amplitudes.findIndex((a) => Math.round(a * 1e6) === Math.round(amplitude * 1e6));
    const label = `${findingLabel(i)}${amplitude === null ? '' : ` ${short(amplitude, 4)} mm`}`;
    spans.push({ label, lo: f.lo_hz, hi: f.hi_hz, color: k >= 0 ? palette[k % palette.length] : '', note: `${label}: ${f.text || ''}` });
  });
  return spans;
}

// The flags of the sample's points (GET /api/samples/{id}/frf), by amplitude and frequency.
export function flagsByPoint(points) {
  const flags = new Map();
  for (const p of points || []) {
    if (!p.flags || !p.flags.length) continue;
    const key = pointKey(p.amplitude_mm, p.frequency_hz);
    flags.set(key, [...new Set([...(flags.get(key) || []), ...p.flags])].sort());
  }
  return flags;
}

// A cross at (f, y(j)) for each point j of the series s that a flagged dwell was measured at.
export function flaggedMarks(s, flags, y) {
  const marks = [];
  s.frequency_hz.forEach((f, j) => {
    const found = flags.get(pointKey(s.amplitude_mm, f));
    if (found) marks.push({ x: f, y: y(j), note: `${short(s.amplitude_mm, 4)} mm, ${short(f, 4)} Hz: ${found.join(', ')}` });
  });
  return marks;
}

// The paper's comparison figures as choices of stored samples (Table 2's configurations):
// Fig. 5 the main rubber and the three HEM types, Fig. 6 the track lengths, Fig. 7 the
// orifices, Fig. 8 the disturbing plate. Each takes the first sample of a configuration, so it
// works on the demo data and on any database holding such samples.

const withData = (samples) => samples.filter((s) => s.run_count > 0).sort((a, b) => a.id - b.id);
const firstOfKind = (samples, kind) => samples.find((s) => s.kind === kind);
// One sample per distinct value of key (rounded), first by id.
function onePer(samples, key) {
  const seen = new Map();
  for (const s of samples) {
    const value = key(s);
    if (value !== undefined && !seen.has(value)) seen.set(value, s);
  }
  return [...seen.entries()].sort((a, b) => b[0] - a[0]).map(([, s]) => s);
}
const trackLength = (s) => (s.geometry.li_m !== undefined ? Math.round(s.geometry.li_m * 1e4) : undefined);
const orificeArea = (s) => (s.geometry.Ai_m2 !== undefined ? Math.round(s.geometry.Ai_m2 * 1e8) : undefined);
const tracks = (samples) => onePer(samples.filter((s) => s.kind === 'inertia_track'), trackLength);
const orifices = (samples) => onePer(samples.filter((s) => s.kind === 'orifice'), orificeArea);

export const figures = [
  {
    id: '5', title: 'Fig. 5: main rubber and the three HEM types',
    pick: (all) => {
      const s = withData(all);
      return [firstOfKind(s, 'rubber'), tracks(s)[0], firstOfKind(s, 'track_decoupler'), firstOfKind(s, 'track_decoupler_plate')];
    },
  },
  { id: '6', title: 'Fig. 6: three inertia-track lengths', pick: (all) => tracks(withData(all)) },
  {
    id: '7', title: 'Fig. 7: two orifices and the long track',
    pick: (all) => { const s = withData(all); return [tracks(s)[0], ...orifices(s).reverse()]; },
  },
  {
    id: '8', title: 'Fig. 8: the disturbing plate on the larger orifice',
    pick: (all) => { const s = withData(all); return [orifices(s)[0], firstOfKind(s, 'orifice_plate')]; },
  },
];

export const figureSamples = (figure, samples) => figure.pick(samples).filter(Boolean);

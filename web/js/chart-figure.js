// A page-drawn chart (svg-chart.js) in a figure with hover read-outs and SVG export.

import { h, uid } from './dom.js';
import { svgButton } from './export.js';
import { short } from './format.js';
import { attachReadout } from './readout.js';
import { palette, renderChart } from './svg-chart.js';

// spec: as renderChart; unit: of y, for the read-out; name(): the export file name.
export function chartFigure(spec, { unit = '', yName = 'y', name }) {
  const chart = renderChart(spec);
  const status = h('p', { class: 'readout', id: uid('readout'), 'aria-live': 'polite' });
  const figure = h('figure', { class: 'plot-figure', 'aria-label': `${spec.title}; arrow keys read the points` }, chart.svg);
  const curves = spec.series.map((s, i) => ({
    color: s.color || palette[i % palette.length],
    points: s.points.filter(([x, y]) => Number.isFinite(x) && Number.isFinite(y) && !(spec.logX && x <= 0))
      .map(([x, y]) => {
        const [px, py] = chart.toPixel(x, y);
        return { px, py, text: `${s.label}: ${short(x, 4)} Hz, ${yName} = ${short(y, 4)} ${unit}` };
      }),
  }));
  attachReadout(figure, chart.svg, curves, [], status);
  return h('div', { class: 'chart' },
    h('div', { class: 'toolbar end' }, svgButton(() => chart.text, name)), figure, status);
}

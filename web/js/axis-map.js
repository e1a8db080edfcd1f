// The data-to-pixel map of a server-rendered plot, recovered from its markers: the SVG draws
// measured series as circles in the order of the plot's JSON points, so a least-squares line
// through (frequency, cx) and (value, cy) gives both axes, linear or logarithmic in frequency.

function fitLine(pairs) {
  const n = pairs.length;
  if (n < 2) return null;
  let sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const [x, y] of pairs) { sx += x; sy += y; sxx += x * x; sxy += x * y; }
  const det = n * sxx - sx * sx;
  if (!(Math.abs(det) > 1e-12 * Math.max(1, sxx * n))) return null;
  const slope = (n * sxy - sx * sy) / det;
  return { slope, offset: (sy - slope * sx) / n };
}

export const usable = (x, y, logX) =>
  Number.isFinite(x) && Number.isFinite(y) && !(logX && x <= 0);

// series: the JSON plot's series ({kind, points: [[f, v], ...]}), in the SVG's order.
// Returns toPixel(f, v) -> [px, py] in SVG user units, or null when the plot has too few markers.
export function inferAxisMap(svg, series, logX) {
  const groups = svg.querySelectorAll('g.series');
  const xs = [], ys = [];
  const X = (f) => (logX ? Math.log10(f) : f);
  series.forEach((s, index) => {
    if (s.kind !== 'measured' || !groups[index]) return;
    const circles = groups[index].querySelectorAll('circle');
    const points = s.points.filter(([x, y]) => usable(x, y, logX));
    if (circles.length !== points.length) return;
    points.forEach(([x, y], i) => {
      xs.push([X(x), Number(circles[i].getAttribute('cx'))]);
      ys.push([y, Number(circles[i].getAttribute('cy'))]);
    });
  });
  const fx = fitLine(xs), fy = fitLine(ys);
  if (!fx || !fy) return null;
  return (f, v) => [fx.offset + fx.slope * X(f), fy.offset + fy.slope * v];
}

// Plots the page draws itself (the compare view, a diagnosis's before/after curves), in the
// style of the server's SVG plots: frame, grid, ticks, legend on the right, markers for
// measurements, dashed lines for models, shaded bands of x (spans: a diagnosis's findings; a
// line where a span is one x) and crosses (marks: flagged dwells). Returns the SVG text (for
// export), the element and the data-to-pixel map (for read-outs).

import { inlineSvg } from './inline-svg.js';

export const palette = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000', '#F0E442'];

const escape = (text) => String(text).replace(/[&<>"']/g, (c) => ({
  '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&apos;',
}[c]));
const px = (v) => v.toFixed(2);
// A series' line pattern: dash (an SVG dash array) or dashed (the model's 6 4).
const dash = (s) => (s.dash ? ` stroke-dasharray="${s.dash}"` : s.dashed ? ' stroke-dasharray="6 4"' : '');

function niceTicks(lo, hi, target) {
  if (!(hi > lo)) return { ticks: [lo], step: 1 };
  const raw = (hi - lo) / target;
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
  const ticks = [];
  for (let t = Math.ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push(Math.abs(t) < 1e-12 * step ? 0 : t);
  }
  return { ticks, step };
}

function logTicks(lo, hi) {
  const ticks = [];
  for (let decade = 10 ** Math.floor(Math.log10(lo)); decade <= hi; decade *= 10) {
    for (const m of [1, 2, 5]) {
      const t = m * decade;
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push(t);
    }
  }
  return ticks;
}

function tickLabel(v, step) {
  if (v === 0) return '0';
  if (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3) return v.toPrecision(3);
  return v.toFixed(Math.max(0, -Math.floor(Math.log10(step) + 1e-9)));
}

const diamond = (x, y, colour, cls) => `<path${cls ? ` class="${cls}"` : ''} d="M${px(x)},${px(y - 7)}L${px(x + 7)},${px(y)}L${px(x)},${px(y + 7)}L${px(x - 7)},${px(y)}Z" fill="#ffffff" fill-opacity="0.6" stroke="${colour}" stroke-width="2"/>`;

// The spans' shade, as the server draws it (server/src/svg_plot.cpp).
const spanGrey = '#888888';
const spanOpacity = '0.16';
const cross = (x, y) => `<path class="mark" d="M${px(x - 6)},${px(y - 6)}L${px(x + 6)},${px(y + 6)}M${px(x - 6)},${px(y + 6)}L${px(x + 6)},${px(y - 6)}" stroke="#000000" stroke-width="2" fill="none"/>`;

// spans: [{label, lo, hi, color, note}]; marks: [{x, y, note}]; spansLabel, marksLabel: their
// legend entries.
export function renderChart({
  title, xLabel, yLabel, logX = false, series, width = 800, height = 500, zeroLine = false,
  spans = [], marks = [], spansLabel = 'finding (band)', marksLabel = 'flagged dwell',
}) {
  const ok = ([x, y]) => Number.isFinite(x) && Number.isFinite(y) && !(logX && x <= 0);
  let xLo = Infinity, xHi = -Infinity, yLo = Infinity, yHi = -Infinity;
  for (const p of [...series.flatMap((s) => s.points), ...marks.map((m) => [m.x, m.y])].filter(ok)) {
    xLo = Math.min(xLo, p[0]); xHi = Math.max(xHi, p[0]);
    yLo = Math.min(yLo, p[1]); yHi = Math.max(yHi, p[1]);
  }
  if (!Number.isFinite(xLo)) { xLo = logX ? 1 : 0; xHi = logX ? 10 : 1; yLo = 0; yHi = 1; }
  if (zeroLine) { yLo = Math.min(yLo, 0); yHi = Math.max(yHi, 0); }
  if (xHi === xLo) { xHi = xLo * 1.1 + 1; xLo = logX ? xLo / 1.1 : xLo - 1; }
  if (yHi === yLo) { yHi = yLo + 1; yLo -= 1; }
  const margin = 0.05 * (yHi - yLo);
  yLo -= margin; yHi += margin;
  const xTicks = logX ? { ticks: logTicks(xLo, xHi), step: 1 } : niceTicks(xLo, xHi, 8);
  const yTicks = niceTicks(yLo, yHi, 6);
  if (!logX) { xLo = Math.min(xLo, xTicks.ticks[0]); xHi = Math.max(xHi, xTicks.ticks.at(-1)); }
  yLo = Math.min(yLo, yTicks.ticks[0]); yHi = Math.max(yHi, yTicks.ticks.at(-1));

  const longest = Math.max(0, ...series.filter((s) => s.legend !== false).map((s) => s.label.length));
  const left = 78, top = 44, bottom = 62, right = Math.max(170, 46 + 7.2 * longest);
  const X = (x) => (logX ? Math.log10(x) : x);
  const mapX = (x) => left + ((X(x) - X(xLo)) / (X(xHi) - X(xLo))) * (width - right - left);
  const mapY = (y) => height - bottom - ((y - yLo) / (yHi - yLo)) * (height - bottom - top);
  const out = [];
  out.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="13">`);
  out.push(`<title>${escape(title)}</title>`, '<rect width="100%" height="100%" fill="#ffffff"/>');
  out.push(`<text x="${px(width / 2)}" y="24" text-anchor="middle" font-size="16" font-weight="bold">${escape(title)}</text>`);
  out.push('<g class="grid" stroke="#dddddd" stroke-width="1">');
  for (const t of xTicks.ticks) out.push(`<line x1="${px(mapX(t))}" y1="${top}" x2="${px(mapX(t))}" y2="${height - bottom}"/>`);
  for (const t of yTicks.ticks) out.push(`<line x1="${left}" y1="${px(mapY(t))}" x2="${px(width - right)}" y2="${px(mapY(t))}"/>`);
  out.push('</g>');
  if (zeroLine) out.push(`<line x1="${left}" y1="${px(mapY(0))}" x2="${px(width - right)}" y2="${px(mapY(0))}" stroke="#222222" stroke-width="1"/>`);
  out.push('<g class="ticks" fill="#222222">');
  for (const t of xTicks.ticks) {
    out.push(`<text x="${px(mapX(t))}" y="${height - bottom + 18}" text-anchor="middle">${logX ? tickLabel(t, t) : tickLabel(t, xTicks.step)}</text>`);
  }
  for (const t of yTicks.ticks) {
    out.push(`<text x="${left - 8}" y="${px(mapY(t) + 4)}" text-anchor="end">${tickLabel(t, yTicks.step)}</text>`);
  }
  out.push('</g>');
  out.push(`<rect x="${left}" y="${top}" width="${px(width - right - left)}" height="${height - bottom - top}" fill="none" stroke="#222222"/>`);
  out.push(`<text x="${px((left + width - right) / 2)}" y="${height - 18}" text-anchor="middle">${escape(xLabel)}</text>`);
  const midY = px((top + height - bottom) / 2);
  out.push(`<text x="18" y="${midY}" text-anchor="middle" transform="rotate(-90 18 ${midY})">${escape(yLabel)}</text>`);
  out.push(`<defs><clipPath id="frame"><rect x="${left}" y="${top}" width="${px(width - right - left)}" height="${height - bottom - top}"/></clipPath></defs>`);
  // Under the curves: each span over its band, its label at the frame's top in the first of
  // four rows where it overlaps no label before it (6.5 px a character), as the server does.
  const rows = [[], [], [], []];
  const placeLabel = (l, r, i) => {
    const row = rows.findIndex((taken) => taken.every(([a, b]) => !(l < b + 4 && a < r + 4)));
    if (row < 0) return i % rows.length;
    rows[row].push([l, r]);
    return row;
  };
  spans.forEach((span, i) => {
    const lo = Math.min(span.lo, span.hi), hi = Math.max(span.lo, span.hi);
    if (!Number.isFinite(lo) || !Number.isFinite(hi) || (logX && lo <= 0)) return;
    const x0 = mapX(lo), x1 = mapX(hi), colour = escape(span.color || spanGrey);
    const rightHalf = x0 > (left + width - right) / 2;
    const anchor = rightHalf ? x1 - 3 : x0 + 3, extent = 6.5 * [...span.label].length;
    const row = rightHalf ? placeLabel(anchor - extent, anchor, i) : placeLabel(anchor, anchor + extent, i);
    out.push(`<g class="span" clip-path="url(#frame)"><title>${escape(span.note || span.label)}</title>`
      + (x1 > x0
        ? `<rect x="${px(x0)}" y="${top}" width="${px(x1 - x0)}" height="${height - bottom - top}" fill="${colour}" fill-opacity="${spanOpacity}"/>`
        : `<line x1="${px(x0)}" y1="${top}" x2="${px(x0)}" y2="${height - bottom}" stroke="${colour}" stroke-width="2" stroke-dasharray="2 3"/>`)
      + `<text x="${px(anchor)}" y="${top + 14 + 14 * row}" font-size="11"${rightHalf ? ' text-anchor="end"' : ''} fill="#222222">${escape(span.label)}</text></g>`);
  });
  series.forEach((s, i) => {
    const colour = s.color || palette[i % palette.length];
    const points = s.points.filter(ok);
    out.push(`<g class="series${s.paper ? ' paper' : ''}" clip-path="url(#frame)"><title>${escape(s.label)}</title>`);
    if (s.line !== false && points.length) {
      const d = points.map(([x, y], j) => `${j ? 'L' : 'M'}${px(mapX(x))},${px(mapY(y))}`).join('');
      out.push(`<path d="${d}" fill="none" stroke="${colour}" stroke-width="${s.width || 2}"${dash(s)}/>`);
    }
    if (s.markers) {
      for (const [x, y] of points) out.push(`<circle cx="${px(mapX(x))}" cy="${px(mapY(y))}" r="3" fill="${colour}"/>`);
    }
    // A number the paper prints: a hollow diamond, apart from the measured points' dots.
    if (s.paper && s.line === false) {
      for (const [x, y] of points) out.push(diamond(mapX(x), mapY(y), colour, 'paper-mark'));
    }
    out.push('</g>');
  });
  // Over the curves: the marks, each with its note.
  for (const m of marks.filter((mark) => ok([mark.x, mark.y]))) {
    out.push(`<g class="flagged"><title>${escape(m.note)}</title>${cross(mapX(m.x), mapY(m.y))}</g>`);
  }
  // The legend: every series but those marked legend: false (a series without points is a key).
  const keyed = series.map((s, i) => ({ s, i })).filter(({ s }) => s.legend !== false);
  keyed.forEach(({ s, i }, row) => {
    const colour = s.color || palette[i % palette.length];
    const y = top + 8 + 20 * row, x = width - right + 16;
    out.push(`<g class="legend"><line x1="${x}" y1="${y}" x2="${x + 24}" y2="${y}" stroke="${colour}" stroke-width="2"${dash(s)}${s.line === false ? ' stroke-opacity="0"' : ''}/>`
      + `${s.markers ? `<circle cx="${x + 12}" cy="${y}" r="3" fill="${colour}"/>` : ''}`
      + `${s.paper && s.line === false ? diamond(x + 12, y, colour, '') : ''}`
      + `<text x="${x + 30}" y="${y + 4}">${escape(s.label)}</text></g>`);
  });
  let row = keyed.length;
  const x = width - right + 16;
  if (spans.length) {
    const y = top + 8 + 20 * row++;
    out.push(`<g class="legend"><rect x="${x}" y="${y - 6}" width="24" height="12" fill="${spanGrey}" fill-opacity="${spanOpacity}"/><text x="${x + 30}" y="${y + 4}">${escape(spansLabel)}</text></g>`);
  }
  if (marks.length) {
    const y = top + 8 + 20 * row;
    out.push(`<g class="legend">${cross(x + 12, y)}<text x="${x + 30}" y="${y + 4}">${escape(marksLabel)}</text></g>`);
  }
  out.push('</svg>\n');
  const text = out.join('\n');
  return { text, svg: inlineSvg(text), toPixel: (x, y) => [mapX(x), mapY(y)] };
}

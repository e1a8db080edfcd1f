// Hover and keyboard read-outs on an inline SVG plot. The pointer picks the nearest point of any
// curve or fixed point; with the plot focused, ←/→ step along a curve, ↑/↓ change curve, Esc
// hides. The text shows in a tooltip and in a polite live region for screen readers.

import { h } from './dom.js';

const SVG = 'http://www.w3.org/2000/svg';
const NEAR = 40;  // SVG user units

// curves: [{color, points: [{px, py, text}]}]; marks: [{px, py, text}] (the fixed points).
export function attachReadout(figure, svg, curves, marks, status) {
  const tip = h('div', { class: 'readout-tip', 'aria-hidden': 'true', hidden: true });
  const marker = document.createElementNS(SVG, 'circle');
  marker.setAttribute('r', '6');
  marker.setAttribute('fill', 'none');
  marker.setAttribute('stroke-width', '2.5');
  marker.setAttribute('class', 'readout-marker');
  marker.setAttribute('visibility', 'hidden');
  svg.append(marker);
  figure.append(tip);
  figure.tabIndex = 0;
  figure.setAttribute('aria-describedby', status.id);

  const groups = [...curves.filter((c) => c.points.length), { color: '#000', points: marks }]
    .filter((c) => c.points.length);
  let cursor = null;  // {curve, index}

  function show(curveIndex, pointIndex, announce) {
    cursor = { curve: curveIndex, index: pointIndex };
    const curve = groups[curveIndex];
    const point = curve.points[pointIndex];
    marker.setAttribute('cx', point.px);
    marker.setAttribute('cy', point.py);
    marker.setAttribute('stroke', curve.color);
    marker.setAttribute('visibility', 'visible');
    tip.textContent = point.text;
    tip.hidden = false;
    const screen = new DOMPoint(point.px, point.py).matrixTransform(svg.getScreenCTM());
    const box = figure.getBoundingClientRect();
    const left = screen.x - box.left, top = screen.y - box.top;
    tip.style.left = `${Math.min(left + 12, box.width - tip.offsetWidth - 4)}px`;
    tip.style.top = `${Math.max(top - tip.offsetHeight - 10, 4)}px`;
    if (announce) status.textContent = point.text;
  }

  function hide() {
    marker.setAttribute('visibility', 'hidden');
    tip.hidden = true;
  }

  svg.addEventListener('pointermove', (event) => {
    const matrix = svg.getScreenCTM();
    if (!matrix) return;
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(matrix.inverse());
    let best = null, bestDistance = NEAR;
    groups.forEach((curve, c) => curve.points.forEach((point, i) => {
      const d = Math.hypot(point.px - p.x, point.py - p.y);
      if (d < bestDistance) { bestDistance = d; best = [c, i]; }
    }));
    if (best) show(best[0], best[1], false); else hide();
  });
  svg.addEventListener('pointerleave', hide);

  figure.addEventListener('keydown', (event) => {
    if (!groups.length) return;
    if (event.key === 'Escape') { hide(); return; }
    const step = { ArrowRight: [0, 1], ArrowLeft: [0, -1], ArrowDown: [1, 0], ArrowUp: [-1, 0] }[event.key];
    if (!step) return;
    event.preventDefault();
    if (!cursor) { show(0, 0, true); return; }
    let { curve, index } = cursor;
    if (step[0]) {
      const x = groups[curve].points[index].px;
      curve = (curve + step[0] + groups.length) % groups.length;
      index = nearestByX(groups[curve].points, x);
    } else {
      index = Math.min(Math.max(index + step[1], 0), groups[curve].points.length - 1);
    }
    show(curve, index, true);
  });
  figure.addEventListener('blur', hide);
}

function nearestByX(points, x) {
  let best = 0;
  points.forEach((p, i) => { if (Math.abs(p.px - x) < Math.abs(points[best].px - x)) best = i; });
  return best;
}

// A server-rendered SVG document placed inline in the page, so that it scales with the layout,
// can be read out on hover and exported as it came. Its ids (the clip path) are made unique,
// since several plots share one document.

import { uid } from './dom.js';

export function inlineSvg(text) {
  const prefix = uid('svg');
  const unique = text
    .replace(/\bid="([^"]+)"/g, `id="${prefix}-$1"`)
    .replace(/url\(#([^)]+)\)/g, `url(#${prefix}-$1)`);
  const parsed = new DOMParser().parseFromString(unique, 'image/svg+xml');
  if (parsed.documentElement.nodeName !== 'svg' || parsed.querySelector('parsererror')) {
    throw new Error('the server sent a plot that is not valid SVG');
  }
  const svg = document.importNode(parsed.documentElement, true);
  const title = svg.querySelector('title');
  svg.removeAttribute('width');
  svg.removeAttribute('height');
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', title ? title.textContent : 'plot');
  svg.classList.add('plot');
  return svg;
}

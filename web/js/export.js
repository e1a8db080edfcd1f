// Export of plots (SVG) and tables (CSV) as downloads.

import { h } from './dom.js';

export function download(fileName, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const link = h('a', { href: url, download: fileName, hidden: true });
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

// A spreadsheet reads a cell that begins with = + - @ (or a tab or return) as a formula (CSV
// injection, OWASP): such a cell, a sample's name say, gets a leading ' and stays text. Numbers
// such as -1.5 stay numbers.
const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
export function csvSafe(value) {
  return /^[=+\-@\t\r]/.test(value) && !NUMBER.test(value) ? `'${value}` : value;
}

function csvCell(text) {
  const value = csvSafe(String(text).replace(/\s+/g, ' ').trim());
  return /[",\n]/.test(value) ? `"${value.replace(/"/g, '""')}"` : value;
}

// The table as it reads: header rows and body rows, one CSV row each (UTF-8, comma).
export function tableToCsv(table) {
  const rows = [...table.querySelectorAll('tr')].map((row) =>
    [...row.children].map((cell) => csvCell(cell.dataset.csv ?? cell.textContent)).join(','));
  return `${rows.join('\n')}\n`;
}

// A button that downloads the table as CSV; `name` gives the file name.
export function csvButton(getTable, name) {
  return h('button', {
    type: 'button', class: 'export', 'data-export': 'csv',
    onclick: () => { const t = getTable(); if (t) download(`${name()}.csv`, tableToCsv(t), 'text/csv'); },
  }, 'Export CSV');
}

// A button that downloads an SVG document; getSvg returns its text.
export function svgButton(getSvg, name) {
  return h('button', {
    type: 'button', class: 'export', 'data-export': 'svg',
    onclick: () => { const text = getSvg(); if (text) download(`${name()}.svg`, text, 'image/svg+xml'); },
  }, 'Export SVG');
}

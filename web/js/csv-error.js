// Where a CSV error points: the server's messages name "line N, column M (name)"; show that
// line of the file with the offending field marked.

import { h } from './dom.js';

export function csvErrorDetail(fileText, message) {
  const line = /\bline (\d+)/.exec(message);
  if (!line) return null;
  const number = Number(line[1]);
  const text = fileText.split(/\r?\n/)[number - 1];
  if (text === undefined) return null;
  const column = /\bcolumn (\d+)/.exec(message);
  const gutter = h('span', { class: 'gutter' }, `${number} │ `);
  if (!column) return h('pre', { class: 'csv-line' }, gutter, text);
  const fields = text.split(',');
  const index = Number(column[1]) - 1;
  return h('pre', { class: 'csv-line' }, gutter, fields.flatMap((field, i) => {
    const cell = i === index ? h('mark', {}, field || ' ') : field;
    return i ? [',', cell] : [cell];
  }));
}

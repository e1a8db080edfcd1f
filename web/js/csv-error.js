// Where a CSV error points: the server's messages name "line N, column M (name)"; show that
// line of the file with the offending field marked (fields split at the profile's delimiter:
// ',' for hem's formats, ';' or a tab for some rigs' exports; "whitespace" for runs of blanks).

import { h } from './dom.js';

export function csvErrorDetail(fileText, message, delimiter = ',') {
  const line = /\bline (\d+)/.exec(message);
  if (!line) return null;
  const number = Number(line[1]);
  const text = fileText.split(/\r?\n/)[number - 1];
  if (text === undefined) return null;
  const column = /\bcolumn (\d+)/.exec(message);
  const gutter = h('span', { class: 'gutter' }, `${number} │ `);
  if (!column) return h('pre', { class: 'csv-line' }, gutter, text);
  // Split keeping the separators, so that the line shows as written.
  const parts = text.split(delimiter === 'whitespace' ? /(\s+)/ : new RegExp(`(${delimiter.replace(/[|\\]/g, '\\$&')})`));
  const fields = parts.filter((_, i) => i % 2 === 0);
  const separators = parts.filter((_, i) => i % 2 === 1);
  const index = Number(column[1]) - 1;
  return h('pre', { class: 'csv-line' }, gutter, fields.flatMap((field, i) => {
    const cell = i === index ? h('mark', {}, field || ' ') : field;
    return i ? [separators[i - 1], cell] : [cell];
  }));
}

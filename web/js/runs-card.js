// The runs of a sample: where each came from, its format and its dwells.

import { h, table } from './dom.js';
import { csvButton } from './export.js';
import { dateTime, slug } from './format.js';

export function runsCard(sample) {
  const rows = sample.runs.map((r) => [String(r.id), r.file_name || '–', r.format, r.source,
    r.protocol || '–', String(r.dwell_count), dateTime(r.created_at)]);
  const list = table(['#', 'file', 'format', 'source', 'protocol', 'dwells', 'stored'], rows, { className: 'runs' });
  return h('section', { class: 'card', 'aria-labelledby': `runs-${sample.id}` },
    h('div', { class: 'card-head' }, h('h3', { id: `runs-${sample.id}` }, `Runs (${sample.runs_total})`),
      csvButton(() => list, () => `${slug(sample.name)}-runs`)),
    h('div', { class: 'table-wrap' }, list),
    // GET /api/samples/{id} gives the first page of the runs; the rest are a page away.
    sample.runs.length < sample.runs_total
      ? h('p', { class: 'muted' }, `The first ${sample.runs.length} of ${sample.runs_total} runs; `,
        h('a', { href: sample.runs_next }, 'the next page as JSON'), '.')
      : null);
}

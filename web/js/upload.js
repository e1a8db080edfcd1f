// Upload of runs to a sample: CSV files (hem-timeseries v1 or hem-frf v1) dropped on the zone
// or chosen with the button, each posted as text/csv. A bad file stores nothing; its error is
// shown in place, under the file's name, with the line it names.

import { postCsv } from './api.js';
import { csvErrorDetail } from './csv-error.js';
import { fill, h } from './dom.js';

export function uploadZone(sample, { onUploaded }) {
  const input = h('input', {
    type: 'file', accept: '.csv,text/csv', multiple: true, hidden: true, 'data-testid': 'upload-input',
    onchange: () => { uploadAll([...input.files]); input.value = ''; },
  });
  const results = h('ul', { class: 'upload-results', 'aria-live': 'polite' });
  const zone = h('div', { class: 'dropzone', 'data-testid': 'dropzone' },
    h('p', {}, 'Drop CSV files here (hem-timeseries v1 or hem-frf v1), or'),
    input, h('button', { type: 'button', onclick: () => input.click() }, 'Choose files…'));
  for (const type of ['dragenter', 'dragover']) {
    zone.addEventListener(type, (event) => { event.preventDefault(); zone.classList.add('over'); });
  }
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (event) => {
    event.preventDefault();
    zone.classList.remove('over');
    uploadAll([...event.dataTransfer.files]);
  });
  async function uploadAll(files) {
    let stored = 0;
    for (const file of files) {
      const item = h('li', { class: 'pending' }, h('strong', {}, file.name), ': uploading…');
      results.prepend(item);
      const text = await file.text();
      try {
        const run = await postCsv(`/api/samples/${sample.id}/runs?file_name=${encodeURIComponent(file.name)}`, text);
        item.className = 'ok';
        item.replaceChildren(h('strong', {}, file.name), `: stored as run ${run.id}, ${run.dwell_count} dwells (${run.format}).`);
        stored += 1;
      } catch (error) {
        item.className = 'error';
        item.setAttribute('role', 'alert');
        fill(item, h('strong', {}, file.name), ': not stored. ', h('span', { class: 'message' }, error.message),
          csvErrorDetail(text, error.message));
      }
    }
    if (stored) onUploaded();
  }

  return h('section', { class: 'card', 'aria-label': 'upload runs' },
    h('h3', {}, 'Upload runs'), zone, results);
}

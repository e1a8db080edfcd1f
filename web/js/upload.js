// Upload of runs to a sample: files dropped on the zone or chosen with the button, in hem's own
// formats or as a rig's software wrote them, read with a rig profile (docs/formats.md, "Rig
// profiles"). Each import is previewed first (POST /api/import/preview: the profile, detected or
// chosen, where it read each quantity, the first rows): the person sees what hem read before
// anything is stored, can choose another profile, and stores it on "Store as run". Files of a
// profile that reads one file per dwell make one run together; other files a run each. A bad
// file stores nothing; its error is shown in place, under the file's name, with the line it
// names and the offending field marked.

import { getJson, postCsv, postJson } from './api.js';
import { csvErrorDetail } from './csv-error.js';
import { fill, h } from './dom.js';
import { sig } from './format.js';

const HEM = 'hem';

// What a preview's rows hold, in the units the dashboard shows everywhere (mm, N/mm).
const rowColumns = {
  amplitude_m: { label: 'amplitude', unit: 'mm', scale: 1e3 },
  frequency_hz: { label: 'frequency', unit: 'Hz', scale: 1 },
  time_s: { label: 'time', unit: 's', scale: 1 },
  displacement_m: { label: 'displacement', unit: 'mm', scale: 1e3 },
  force_n: { label: 'force', unit: 'N', scale: 1 },
  k_n_per_m: { label: 'k', unit: 'N/mm', scale: 1e-3 },
  k2_n_per_m: { label: "k'", unit: 'N/mm', scale: 1e-3 },
};

function query(profile, fileName) {
  const parts = [];
  if (profile) parts.push(`profile=${encodeURIComponent(profile)}`);
  if (fileName !== undefined) parts.push(`file_name=${encodeURIComponent(fileName)}`);
  return parts.length ? `?${parts.join('&')}` : '';
}

// One file as text/csv, several as JSON (one run).
function send(path, files, profile) {
  if (files.length === 1) return postCsv(`${path}${query(profile, files[0].name)}`, files[0].text);
  return postJson(`${path}${query(profile)}`, { files: files.map((f) => ({ name: f.name, text: f.text })) });
}

function profileSelect(profiles, selected, onchange) {
  const select = h('select', { 'data-testid': 'import-profile', onchange: () => { if (select.value) onchange(select.value); } },
    selected ? null : h('option', { value: '' }, 'choose a profile…'),
    h('option', { value: HEM }, "hem format (hem's own CSV)"),
    profiles.map((p) => h('option', { value: p.name }, `${p.name}${p.built_in ? '' : ' (the lab’s)'}`)));
  select.value = selected || '';
  return select;
}

function mappingText(preview) {
  return preview.columns.map((c) => `${c.key} ← ${c.column ? `“${c.from}”` : `metadata “${c.from}”`} (${c.unit})`).join(', ');
}

function rowsTable(preview) {
  const several = preview.files.length > 1;
  const columns = preview.row_columns.map((name) => rowColumns[name]);
  return h('div', { class: 'table-wrap' }, h('table', { class: 'preview-rows', 'data-testid': 'preview-rows' },
    h('caption', {}, `The first ${preview.rows.length} rows as read`),
    h('thead', {}, h('tr', {}, several ? h('th', { scope: 'col' }, 'file') : null, h('th', { scope: 'col' }, 'line'),
      columns.map((c) => h('th', { scope: 'col' }, `${c.label} (${c.unit})`)))),
    h('tbody', {}, preview.rows.map((row) => h('tr', {}, several ? h('td', {}, row.file) : null, h('td', {}, String(row.line)),
      row.values.map((v, i) => h('td', {}, sig(v * columns[i].scale, 5))))))));
}

function summaryText(preview) {
  const what = preview.kind === 'timeseries' ? 'dwells' : 'points';
  const files = preview.files.length > 1 ? `${preview.files.length} files, ` : '';
  const flagged = preview.flagged ? `, ${preview.flagged} flagged` : '';
  return `${files}${preview.row_count} rows, ${preview.dwell_count} ${what}${flagged} (${preview.format})`;
}

// The card of the sample shown last: the page is drawn anew when a run is stored, and the card
// goes over to the new page as it is, so that the other previews waiting in it stay.
let shown = null;

export function uploadZone(sample, { onUploaded }) {
  if (shown && shown.id === sample.id) {
    shown.onUploaded = onUploaded;
    return shown.element;
  }
  let profiles = null;
  const loadProfiles = async () => {
    if (!profiles) profiles = (await getJson('/api/profiles?limit=1000')).profiles;
    return profiles;
  };
  const input = h('input', {
    type: 'file', accept: '.csv,.txt,text/csv', multiple: true, hidden: true, 'data-testid': 'upload-input',
    onchange: () => { importAll([...input.files]); input.value = ''; },
  });
  const results = h('ul', { class: 'upload-results', 'aria-live': 'polite' });
  const zone = h('div', { class: 'dropzone', 'data-testid': 'dropzone' },
    h('p', {}, 'Drop CSV files here (hem-timeseries v1, hem-frf v1, or a rig\'s export read with a profile), or'),
    input, h('button', { type: 'button', onclick: () => input.click() }, 'Choose files…'));
  for (const type of ['dragenter', 'dragover']) {
    zone.addEventListener(type, (event) => { event.preventDefault(); zone.classList.add('over'); });
  }
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (event) => {
    event.preventDefault();
    zone.classList.remove('over');
    importAll([...event.dataTransfer.files]);
  });

  // An import of one or more files (one run): previewed, then stored or discarded.
  function importItem(files, profile) {
    const title = files.length === 1 ? files[0].name : `${files.length} files: ${files.map((f) => f.name).join(', ')}`;
    const item = h('li', { class: 'pending' }, h('strong', {}, title), ': reading…');
    results.prepend(item);
    const failed = (error, profile) => {
      item.className = 'error';
      item.setAttribute('role', 'alert');
      const named = error.detail && error.detail.profile;
      const used = profiles && profiles.find((p) => p.name === (named || profile));
      const delimiter = used ? used.profile.delimiter : ',';
      const file = files.length === 1 ? files[0] : files.find((f) => error.message.startsWith(`${f.name}: `));
      const read = named || profile;
      fill(item, h('strong', {}, title), ': not stored. ', h('span', { class: 'message' }, error.message),
        file ? csvErrorDetail(file.text, error.message, delimiter) : null,
        h('p', { class: 'import-retry' }, read ? ['Read with ', h('code', {}, read), '; another: '] : 'Read it with: ',
          profileSelect(profiles || [], read, (p) => show(p))));
    };
    const store = async (profile, button) => {
      button.disabled = true;
      try {
        const run = await send(`/api/samples/${sample.id}/runs`, files, profile);
        item.className = 'ok';
        item.removeAttribute('role');
        fill(item, h('strong', {}, title), `: stored as run ${run.id}, ${run.dwell_count} dwells (${run.format}).`);
        card.onUploaded();
      } catch (error) {
        failed(error, profile);
      }
    };
    async function show(profile) {
      item.className = 'pending';
      item.removeAttribute('role');
      fill(item, h('strong', {}, title), ': reading…');
      let preview;
      try {
        await loadProfiles();
        preview = await send('/api/import/preview', files, profile);
      } catch (error) {
        failed(error, profile);
        return null;
      }
      const chosen = preview.profile.name;
      const storeButton = h('button', { type: 'button', class: 'primary', onclick: () => store(chosen, storeButton) }, 'Store as run');
      item.className = 'preview';
      fill(item, h('strong', {}, title), ': ',
        h('label', {}, 'read with ', profileSelect(profiles, chosen, (p) => show(p))),
        preview.profile.detected ? h('span', { class: 'muted' }, ' (detected)') : null,
        h('p', { class: 'import-summary' }, summaryText(preview)),
        h('p', { class: 'muted import-mapping' }, mappingText(preview)),
        rowsTable(preview),
        h('div', { class: 'import-actions' }, storeButton,
          h('button', { type: 'button', onclick: () => item.remove() }, 'Discard')));
      return preview;
    }
    return show(profile);
  }

  async function importAll(chosen) {
    if (!chosen.length) return;
    const files = await Promise.all(chosen.map(async (file) => ({ name: file.name, text: await file.text() })));
    if (files.length === 1) {
      await importItem(files, undefined);
      return;
    }
    // Files of a profile that reads one file per dwell make one run; others a run each.
    let profile = null;
    try {
      await loadProfiles();
      const first = await send('/api/import/preview', [files[0]], undefined);
      profile = profiles.find((p) => p.name === first.profile.name);
    } catch { /* each file shows its own error below */ }
    if (profile && profile.files_make_one_run) {
      await importItem(files, profile.name);
      return;
    }
    for (const file of files) await importItem([file], undefined);
  }

  const card = {
    id: sample.id,
    onUploaded,
    element: h('section', { class: 'card', 'aria-label': 'upload runs' }, h('h3', {}, 'Upload runs'), zone, results),
  };
  shown = card;
  return card.element;
}

// The sample list and, for a chosen sample, its five plots (server-rendered SVG) and its
// fixed points. Plain ES module, no build step.

const properties = [
  ['K', 'modulus K'], ['k', "in-phase k"], ['k2', "out-of-phase k'"], ['phi', 'loss angle φ'],
  ['b', 'damping b'],
];
const units = { P: 'N/mm', Q: 'N/mm', S: 'N/mm', R: 'deg', T: 'N·s/mm' };
let current = { id: null, property: 'K' };

async function json(path) {
  const response = await fetch(path);
  const body = await response.json();
  if (!response.ok) throw new Error(body.error ? body.error.message : response.statusText);
  return body;
}

function cell(row, text) {
  const td = document.createElement('td');
  td.textContent = text;
  row.appendChild(td);
}

function showPlot() {
  const log = document.getElementById('log-axis').checked ? '?log=1' : '';
  const img = document.getElementById('plot');
  img.src = `/api/samples/${current.id}/plots/${current.property}.svg${log}`;
  img.alt = `${current.property} against frequency`;
  for (const button of document.querySelectorAll('[role=tab]')) {
    button.setAttribute('aria-selected', String(button.dataset.property === current.property));
  }
}

async function showSample(sample) {
  current.id = sample.id;
  document.getElementById('sample').hidden = false;
  document.getElementById('sample-title').textContent = `${sample.name} (${sample.kind})`;
  showPlot();
  const fixed = await json(`/api/samples/${sample.id}/fixed-points`);
  const body = document.querySelector('#fixed-points tbody');
  body.replaceChildren();
  for (const label of ['P', 'Q', 'R', 'S', 'T']) {
    for (const point of fixed[label]) {
      const row = document.createElement('tr');
      cell(row, label);
      cell(row, point.frequency_hz.toFixed(2));
      cell(row, `${point.value.toPrecision(4)} ${units[label]}`);
      cell(row, point.spread_hz.toFixed(3));
      cell(row, point.crossings);
      body.appendChild(row);
    }
  }
}

async function main() {
  const tabs = document.getElementById('tabs');
  for (const [property, label] of properties) {
    const button = document.createElement('button');
    button.setAttribute('role', 'tab');
    button.dataset.property = property;
    button.textContent = label;
    button.addEventListener('click', () => { current.property = property; showPlot(); });
    tabs.appendChild(button);
  }
  document.getElementById('log-axis').addEventListener('change', showPlot);
  const { samples } = await json('/api/samples');
  const body = document.querySelector('#samples tbody');
  for (const sample of samples) {
    const row = document.createElement('tr');
    row.tabIndex = 0;
    cell(row, sample.id);
    cell(row, sample.name);
    cell(row, sample.kind);
    cell(row, sample.run_count);
    cell(row, sample.last_change_at.replace('T', ' ').slice(0, 16));
    row.addEventListener('click', () => showSample(sample));
    row.addEventListener('keydown', (e) => { if (e.key === 'Enter') showSample(sample); });
    body.appendChild(row);
  }
  if (samples.length) showSample(samples[0]);
}

main().catch((error) => {
  document.querySelector('main').insertAdjacentHTML('afterbegin', '<p role="alert"></p>');
  document.querySelector('[role=alert]').textContent = `hem: ${error.message}`;
});

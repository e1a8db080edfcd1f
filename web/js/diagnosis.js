// The diagnosis card of a sample: start the diagnosis job (POST /api/samples/{id}/diagnose),
// show its progress, then the report, and adopt the extended model as the sample's model
// (POST /api/samples/{id}/models), which the plots then overlay.

import { getJson, send } from './api.js';
import { hasEndpoint } from './capabilities.js';
import { diagnosisReport } from './diagnosis-report.js';
import { fill, h } from './dom.js';
import { effectLabel } from './effects.js';
import { dateTime, sig } from './format.js';
import { waitForJob } from './job.js';

// rubber: the rubber parts picker (rubber-parts.js), whose body() the request takes.
export function diagnosisCard(sample, rubber, { onModelChanged }) {
  const button = h('button', { type: 'button', class: 'primary', onclick: start }, 'Diagnose');
  const progress = h('progress', { max: '1', value: '0', hidden: true, 'aria-label': 'diagnosis progress' });
  const stage = h('p', { class: 'status', role: 'status' });
  const report = h('div', { class: 'report-holder' });
  const history = h('div', { class: 'history' });
  const heading = `dx-${sample.id}`;
  const element = h('section', { class: 'card', 'aria-labelledby': heading },
    h('h3', { id: heading }, 'Diagnosis: what the model gets wrong'),
    h('p', { class: 'muted' }, 'Fits the paper\'s model and each of ', h('a', { href: '#/help/effects', class: 'effects-help' }, 'the effects it leaves out'),
      ' on part of the data, scores them on the rest, and names the effect that explains what the paper\'s model misses, if any (',
      h('a', { href: '#/help/diagnosis' }, 'the method, its rates and limits'), ').'),
    h('div', { class: 'actions' }, rubber.element, button, progress), stage, history, report);

  async function start() {
    button.disabled = true;
    report.replaceChildren();
    stage.className = 'status';
    stage.textContent = 'Starting the diagnosis…';
    progress.hidden = false;
    progress.value = 0;
    try {
      const body = rubber.body();  // a bad scatter is named before anything is sent
      const answer = await send('POST', `/api/samples/${sample.id}/diagnose`, { json: body });
      let result = answer.body, diagnosisId = answer.body.diagnosis_id;
      if (answer.body.job) {
        const url = answer.headers.get('Location') || `/api/jobs/${answer.body.job.id}`;
        const job = await waitForJob(url, (j) => {
          progress.value = Math.min(Math.max(Number(j.progress) || 0, 0), 1);
          stage.textContent = `${j.status === 'queued' ? 'Queued' : 'Running'}${j.stage ? `: ${j.stage}` : ''} (${Math.round(progress.value * 100)} %)`;
        });
        result = job.result;
        diagnosisId = job.diagnosis_id;
      }
      progress.value = 1;
      stage.textContent = result.cause === 'none' ? 'Diagnosed: no cause beyond the noise.' : `Diagnosed: ${effectLabel(result.cause)}.`;
      showReport(result, diagnosisId);
      loadHistory();
    } catch (error) {
      stage.className = 'status error';
      stage.textContent = `Diagnosis failed: ${error.message}`;
    } finally {
      progress.hidden = true;
      button.disabled = false;
    }
  }

  function showReport(result, diagnosisId) {
    report.replaceChildren(diagnosisReport(result, { sample, diagnosisId, adopt: adoptButton(result) }));
  }

  // Only where there is something to adopt: a named cause with its extended model.
  function adoptButton(result) {
    if (result.cause === 'none' || !result.extended) return null;
    const status = h('span', { class: 'status', role: 'status' });
    const adopt = h('button', {
      type: 'button', class: 'primary',
      onclick: async () => {
        adopt.disabled = true;
        status.className = 'status';
        status.textContent = 'Adopting…';
        try {
          const answer = await send('POST', `/api/samples/${sample.id}/models`,
            { json: { params: result.extended.params, source: 'diagnosis' } });
          const model = answer.body.model || answer.body;
          status.textContent = `Adopted as model ${model.id}; the plots overlay it.`;
          onModelChanged();
        } catch (error) {
          status.className = 'status error';
          status.textContent = `Not adopted: ${error.message}`;
          adopt.disabled = false;
        }
      },
    }, 'Adopt the extended model');
    return h('div', { class: 'actions' }, adopt, status);
  }

  // Earlier diagnoses of the sample, where the server lists them.
  async function loadHistory() {
    if (!hasEndpoint('get', '/api/samples/{id}/diagnoses')) return;
    try {
      const { diagnoses } = await getJson(`/api/samples/${sample.id}/diagnoses`);
      fill(history, diagnoses.length ? h('details', {},
        h('summary', {}, `Earlier diagnoses (${diagnoses.length})`),
        h('ul', {}, diagnoses.map((d) => h('li', {}, h('button', {
          type: 'button', class: 'link',
          onclick: async () => {
            const stored = await getJson(`/api/diagnoses/${d.id}`);
            showReport(stored, d.id);
          },
        }, `${dateTime(d.created)}: ${effectLabel(d.cause)}, gain ×${sig(d.gain, 3)}`))))) : null);
    } catch (error) {
      history.replaceChildren(h('p', { class: 'error' }, error.message));
    }
  }

  loadHistory();
  return { element };
}

// The dashboard on the demo data: the sample list, a sample's five plots with the model and the
// identification, the upload of a bad file, the virtual-rig form, the compare view, the Help
// view (the docs and an effect's page, reached from the Diagnose card), and (on a second server
// with HEM_API_TOKEN) the token dialog.

import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';

const properties = ['K', 'k', 'k2', 'phi', 'b'];
const axisLabels = {
  K: 'dynamic stiffness modulus K (N/mm)', k: 'in-phase stiffness k (N/mm)',
  k2: "out-of-phase stiffness k' (N/mm)", phi: 'loss angle φ (deg)', b: 'equivalent damping b (N·s/mm)',
};

async function downloaded(page, click) {
  const [download] = await Promise.all([page.waitForEvent('download'), click()]);
  return { name: download.suggestedFilename(), text: await readFile(await download.path(), 'utf8') };
}

export const scenarios = [
  {
    name: 'samples: the list shows the 18 demo samples a page at a time, sorted, filtered and searched by the server',
    async run(page, { url, shot }) {
      await page.goto(url);
      const rows = page.locator('#samples tbody tr');
      await rows.first().waitFor();
      assert.equal(await rows.count(), 18);
      const headers = (await page.locator('#samples thead th').allTextContents()).map((t) => t.replace(/ [▲▼]$/, ''));
      assert.deepEqual(headers, ['#', 'name', 'kind', 'runs', 'last change']);
      assert.equal(await page.locator('.pager-status').textContent(), '1–18 of 18');
      assert.ok(await page.locator('.pager-next').isDisabled());
      // Newest change first by default: the last-change column never rises down the page.
      assert.equal(await page.locator('#samples thead th[aria-sort=descending]').textContent(), 'last change ▼');
      const changed = await page.locator('#samples tbody time').evaluateAll((ts) => ts.map((t) => t.getAttribute('datetime')));
      assert.deepEqual(changed, [...changed].sort().reverse());
      // The # column sorts by id, newest first, then (clicked again) oldest first.
      await page.locator('button.sort[data-sort=id]').click();
      await page.locator('#samples thead th[aria-sort=descending]', { hasText: '#' }).waitFor();
      assert.equal((await rows.first().locator('td').allTextContents())[0], '18');
      await page.locator('button.sort[data-sort=id]').click();
      await page.locator('#samples thead th[aria-sort=ascending]', { hasText: '#' }).waitFor();
      const first = await rows.first().locator('td').allTextContents();
      assert.equal(first[1], 'sample 1 (inertia-track-216)');
      assert.equal(first[2], 'inertia track');
      assert.equal(first[3], '1');
      assert.match(first[4], /^\d{4}-\d\d-\d\d \d\d:\d\d$/);
      await shot(page, 'dashboard-01-samples');
      // The kind filter, the name search, and the list as CSV.
      await page.selectOption('#kind-filter', 'orifice');
      await page.locator('.pager-status', { hasText: '1–4 of 4' }).waitFor();
      assert.equal(await rows.count(), 4);
      const csv = await downloaded(page, () => page.getByRole('button', { name: 'Export CSV' }).click());
      assert.equal(csv.text.split('\n')[0], '#,name,kind,runs,last change');
      assert.equal(csv.text.trim().split('\n').length, 5);
      // Cells a spreadsheet would run as formulas are kept text; numbers stay numbers.
      const safe = await page.evaluate(async () => {
        const { csvSafe } = await import('/js/export.js');
        return ['=1+1', '+A1', '-A1', '@SUM(A1)', '-1.5', '+3e-4', 'S1'].map(csvSafe);
      });
      assert.deepEqual(safe, ["'=1+1", "'+A1", "'-A1", "'@SUM(A1)", '-1.5', '+3e-4', 'S1']);
      // The Diagnose form's rubber parts: one, several, and their scatter typed (a fraction).
      const picked = await page.evaluate(async () => {
        const { rubberPartsPicker } = await import('/js/rubber-parts.js');
        const samples = [{ id: 7, kind: 'rubber', run_count: 1, name: 'a' }, { id: 8, kind: 'rubber', run_count: 1, name: 'b' },
          { id: 9, kind: 'rubber', run_count: 0, name: 'no runs' }, { id: 1, kind: 'inertia_track', run_count: 1, name: 'd' }];
        const picker = rubberPartsPicker(samples, { id: 2 });
        const boxes = picker.element.querySelectorAll('input[type=checkbox]');
        const scatter = picker.element.querySelector('input.scatter');
        const out = [picker.body()];
        boxes[1].checked = true;
        out.push(picker.body());
        scatter.value = '2.5';
        out.push(picker.body());
        boxes[0].checked = false;
        boxes[1].checked = false;
        out.push(picker.body());
        scatter.value = '80';
        try { picker.body(); } catch (error) { out.push(error.message); }
        return { out, offered: boxes.length };
      });
      assert.equal(picked.offered, 2);
      assert.deepEqual(picked.out, [{ rubber_sample_id: 7 }, { rubber_sample_ids: [7, 8] },
        { rubber_sample_ids: [7, 8], part_scatter: 0.025 }, { part_scatter: 0.025 },
        'part-to-part scatter: 80 is not a number from 0 to 50 %']);
      // Served with the headers that keep other origins out (a CSP violation fails the run).
      const served = (await page.request.get(url)).headers();
      assert.equal(served['content-security-policy'], "default-src 'self'; frame-ancestors 'none'");
      assert.equal(served['x-content-type-options'], 'nosniff');
      await page.selectOption('#kind-filter', '');
      await page.fill('#sample-search', 'RUBB');
      await page.locator('.pager-status', { hasText: '1–2 of 2' }).waitFor();
      assert.deepEqual(await page.locator('#samples tbody a').allTextContents(), ['sample 7 (rubber)', 'sample 8 (rubber)']);
      await page.fill('#sample-search', 'no such sample');
      await page.locator('p.muted', { hasText: 'No sample matches the search.' }).waitFor();
      await page.fill('#sample-search', '');
      await page.locator('.pager-status', { hasText: '1–18 of 18' }).waitFor();
      // Keyboard only: Tab to a sample's link, Enter opens its page.
      await page.locator('#kind-filter').focus();
      for (let i = 0; i < 12; i += 1) {
        await page.keyboard.press('Tab');
        if (await page.evaluate(() => document.activeElement.closest('#samples tbody') !== null)) break;
      }
      assert.equal(await page.evaluate(() => document.activeElement.textContent), 'sample 1 (inertia-track-216)');
      await page.keyboard.press('Enter');
      await page.locator('h2#sample-title', { hasText: 'sample 1 (inertia-track-216)' }).waitFor();
      assert.match(page.url(), /#\/samples\/1$/);
      // Back to the list: the query is kept for the session.
      await page.goBack();
      await page.locator('#samples thead th[aria-sort=ascending]', { hasText: '#' }).waitFor();
    },
  },
  {
    name: 'decoupler sample: the membrane identified on the type 1 mount the picker offers, each parameter determined or not',
    async run(page, { url, shot }) {
      await page.goto(`${url}#/samples/3`);
      await page.locator('h2#sample-title', { hasText: 'sample 3 (track-decoupler)' }).waitFor();
      // The picker's default: the first inertia-track sample (sample 1: the same track).
      const picker = page.locator('label', { hasText: 'Type 1 mount under the decoupler' }).locator('select');
      assert.equal(await picker.locator('option:checked').textContent(), 'sample 1 (inertia-track-216)');
      await page.getByRole('button', { name: 'Identify' }).click();
      const membrane = page.locator('table.decoupler');
      await membrane.waitFor({ timeout: 60000 });
      const rows = await membrane.locator('tbody tr').allTextContents();
      // The demo's type 2 membrane is compliant: its compliance, mass and losses fitted, its area
      // and the cage held (the model sees no area of its own).
      for (const row of ['cb (membrane compliance)mm/N', 'mm (membrane mass)g', 'h (half-gap)mm']) {
        assert.ok(rows.some((r) => r.startsWith(row) && r.includes('±') && r.endsWith('determined')), `${row}\n${rows.join('\n')}`);
      }
      assert.ok(rows.some((r) => r.startsWith('Ad (membrane area)mm²') && r.endsWith('held')), rows.join('\n'));
      assert.ok(rows.some((r) => r.startsWith('kc (cage)') && r.endsWith('held')), rows.join('\n'));
      const card = await page.locator('div.decoupler').textContent();
      assert.match(card, /with the type 1 model alone; membrane resonance \d+(\.\d+)? Hz; on the type 1 \(track\) sample/);
      // The nuisances tried with the membrane, each said kept or not, with its chi2.
      assert.match(card, /(Tried|Fitted with it): test drift, .*chi2 per dof [\d.]+ with (it|every nuisance), [\d.]+ without/);
      assert.match(card, /(Tried|Fitted with it): rubber amplitude softening, /);
      assert.doesNotMatch(card, /\[object Object\]|undefined|NaN/);
      await shot(page, 'dashboard-04b-decoupler-identified', null, { fullPage: true });
    },
  },
  {
    name: 'sample: five property plots with curves per amplitude, fixed points, hover read-outs and the identified model',
    async run(page, { url, shot }) {
      await page.goto(`${url}#/samples/1`);
      const plot = page.locator('.plot-card svg.plot');
      await plot.waitFor();
      // Before identification: measured curves only.
      assert.equal(await plot.locator('g.series').count(), 6);
      await page.getByRole('button', { name: 'Identify' }).click();
      const identification = page.locator('table.identification');
      await identification.waitFor();
      const rowsText = await identification.locator('tbody tr').allTextContents();
      assert.ok(rowsText.some((r) => r.startsWith('fnHz') && r.includes('±')), rowsText.join('\n'));
      assert.match(await page.locator('.notes').textContent(), /PIM's bias/);
      assert.doesNotMatch(await page.locator('section.card:has(table.identification)').textContent(), /\[object Object\]|undefined|NaN/);
      // The plots now overlay the model: 6 measured + 6 model curves on every property.
      await page.locator('.plot-note', { hasText: 'Dashed: the model' }).waitFor();
      for (const property of properties) {
        await page.locator(`[role=tab][data-tab="${property}"]`).click();
        await page.locator(`.plot-card svg.plot:has(text:text-is("${axisLabels[property]}"))`).waitFor();
        const svg = page.locator('.plot-card svg.plot');
        assert.equal(await svg.locator('g.series').count(), 12, `${property}: curves`);
        assert.ok(await svg.locator('g.series path[stroke-dasharray]').count() >= 6, `${property}: model curves`);
        assert.ok(await svg.locator('g.series circle').count() > 100, `${property}: measured markers`);
        assert.ok(await svg.locator('g.annotation').count() >= 1, `${property}: fixed points`);
        await shot(page, `dashboard-02-plot-${property}`, page.locator('.plot-card'));
      }
      // Hover read-out on a measured point of k.
      await page.locator('[role=tab][data-tab="k"]').click();
      await page.locator(`.plot-card svg.plot:has(text:text-is("${axisLabels.k}"))`).waitFor();
      const marker = page.locator('.plot-card svg.plot g.series').first().locator('circle').nth(6);
      await marker.waitFor();
      const box = await marker.boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      const tip = page.locator('.readout-tip');
      await tip.waitFor();
      assert.match(await tip.textContent(), /^0\.05 mm measured: 50 Hz, k = \d+(\.\d+)? N\/mm$/);
      await shot(page, 'dashboard-03-hover-readout', page.locator('.plot-card'));
      // On a linear frequency axis too, the read-out lands on the points.
      await page.locator('.plot-card label.check input').uncheck();
      await page.locator('.plot-card svg.plot g.ticks text', { hasText: /^150$/ }).first().waitFor();
      const low = page.locator('.plot-card svg.plot g.series').nth(5).locator('circle').nth(1);
      const lowBox = await low.boundingBox();
      await page.mouse.move(lowBox.x + lowBox.width / 2, lowBox.y + lowBox.height / 2);
      await page.locator('.readout-tip', { hasText: /^1 mm measured: 4 Hz, k = / }).waitFor();
      await shot(page, 'dashboard-03-hover-readout-linear', page.locator('.plot-card'));
      await page.locator('.plot-card label.check input').check();
      await page.locator('.plot-card svg.plot g.ticks text', { hasText: /^5$/ }).first().waitFor();
      // Keyboard read-out: focus the plot, arrow keys walk the points.
      await page.locator('.plot-card figure').focus();
      await page.keyboard.press('ArrowRight');
      await page.keyboard.press('ArrowRight');
      assert.match(await page.locator('.plot-card .readout').textContent(), /Hz, k = /);
      // Tabs by keyboard: ArrowRight from k selects k'.
      await page.locator('[role=tab][data-tab="k"]').focus();
      await page.keyboard.press('ArrowRight');
      assert.equal(await page.locator('[role=tab][aria-selected=true]').getAttribute('data-tab'), 'k2');
      // Exports: the plot as SVG, the identification as CSV.
      const svgFile = await downloaded(page, () => page.locator('.plot-card [data-export=svg]').click());
      assert.match(svgFile.name, /^sample-1-inertia-track-216-k2\.svg$/);
      assert.match(svgFile.text, /^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
      const csvFile = await downloaded(page, () => page.locator('section.card:has(table.identification) [data-export=csv]').click());
      assert.match(csvFile.text.split('\n')[0], /^parameter,unit,paper's PIM,"?PIM, bias-corrected"?,global fit,"?reported \(/);
      await page.locator('[role=tab][data-tab="K"]').click();
      await page.locator(`.plot-card svg.plot:has(text:text-is("${axisLabels.K}"))`).waitFor();
      await shot(page, 'dashboard-04-sample-identified', null, { fullPage: true });
    },
  },
  {
    name: 'upload: a bad file dropped on a sample shows its error in place; a good one, a rig export read with its detected profile and two dwell files are previewed, then stored',
    expectHttpErrors: [{ status: 400, url: /\/api\/import\/preview\?file_name=bad-number\.csv$/ }],
    async run(page, { url, shot, fixture }) {
      await page.goto(`${url}#/samples/2`);
      await page.locator('.plot-card svg.plot').waitFor();
      const zone = page.locator('[data-testid=dropzone]');
      const bad = await fixture('bad-number.csv');
      const transfer = await page.evaluateHandle(({ name, text }) => {
        const data = new DataTransfer();
        data.items.add(new File([text], name, { type: 'text/csv' }));
        return data;
      }, { name: 'bad-number.csv', text: bad });
      await zone.dispatchEvent('dragenter', { dataTransfer: transfer });
      await zone.dispatchEvent('drop', { dataTransfer: transfer });
      const error = page.locator('.upload-results li.error');
      await error.waitFor();
      assert.match(await error.textContent(), /bad-number\.csv: not stored\. line 4, column 2 \(frequency_hz\): '2O' is not a number/);
      assert.equal(await error.locator('mark').textContent(), '2O');
      assert.equal(await error.locator('[data-testid=import-profile]').inputValue(), 'hem');
      await error.scrollIntoViewIfNeeded();
      await shot(page, 'dashboard-05-upload-error', page.locator('section[aria-label="upload runs"]'));
      await shot(page, 'dashboard-05-upload-error-page');
      // Nothing was stored; a good file through the file chooser is previewed as hem's own
      // format, and stored on confirm.
      assert.equal(await page.locator('section:has(> .card-head h3:text("Runs (1)"))').count(), 1);
      await page.locator('[data-testid=upload-input]').setInputFiles({
        name: 'good-frf.csv', mimeType: 'text/csv', buffer: Buffer.from(await fixture('good-frf.csv')),
      });
      let preview = page.locator('.upload-results li.preview', { hasText: 'good-frf.csv' });
      await preview.waitFor();
      assert.equal(await preview.locator('[data-testid=import-profile]').inputValue(), 'hem');
      assert.equal(await preview.locator('table.preview-rows tbody tr').count(), 10);
      await preview.getByRole('button', { name: 'Store as run' }).click();
      await page.locator('h3', { hasText: 'Runs (2)' }).waitFor();
      // An LMS Test.Lab-style export (semicolons, decimal commas): its profile detected, its
      // first rows shown in mm and N/mm before anything is stored.
      const exports = new URL('../../data/rig-exports/', import.meta.url);
      const lms = await readFile(new URL('lms-testlab-frf.csv', exports));
      await page.locator('[data-testid=upload-input]').setInputFiles({ name: 'lms-testlab-frf.csv', mimeType: 'text/csv', buffer: lms });
      preview = page.locator('.upload-results li.preview', { hasText: 'lms-testlab-frf.csv' });
      await preview.waitFor();
      assert.equal(await preview.locator('[data-testid=import-profile]').inputValue(), 'lms-testlab-frf');
      assert.match(await preview.textContent(), /\(detected\)20 rows, 20 points \(rig profile lms-testlab-frf\)/);
      assert.deepEqual(await preview.locator('table.preview-rows thead th').allTextContents(),
        ['line', 'amplitude (mm)', 'frequency (Hz)', 'k (N/mm)', "k' (N/mm)"]);
      // Line 9 of the file, "5;0,1;352,306;38,08": |K| 352.306 N/mm at 38.08 degrees.
      assert.deepEqual(await preview.locator('table.preview-rows tbody tr').first().locator('td').allTextContents(),
        ['9', '0.10000', '5.0000', '277.32', '217.29']);
      await preview.scrollIntoViewIfNeeded();
      await shot(page, 'dashboard-05-import-preview', page.locator('section[aria-label="upload runs"]'));
      assert.equal(await page.locator('h3', { hasText: 'Runs (2)' }).count(), 1);  // not stored yet
      await preview.getByRole('button', { name: 'Store as run' }).click();
      await page.locator('h3', { hasText: 'Runs (3)' }).waitFor();
      assert.match(await page.locator('.upload-results li.ok').first().textContent(),
        /lms-testlab-frf\.csv: stored as run \d+, 20 dwells \(rig profile lms-testlab-frf\)\./);
      // Two MTS TestSuite-style files of a dwell each: one run of two dwells.
      const dwellFiles = await Promise.all(['mts-testsuite-dwell-1.csv', 'mts-testsuite-dwell-2.csv'].map(async (name) =>
        ({ name, mimeType: 'text/csv', buffer: await readFile(new URL(name, exports)) })));
      await page.locator('[data-testid=upload-input]').setInputFiles(dwellFiles);
      preview = page.locator('.upload-results li.preview', { hasText: '2 files: mts-testsuite-dwell-1.csv, mts-testsuite-dwell-2.csv' });
      await preview.waitFor();
      assert.equal(await preview.locator('[data-testid=import-profile]').inputValue(), 'mts-testsuite-timeseries');
      assert.match(await preview.textContent(), /2 files, 2048 rows, 2 dwells \(rig profile mts-testsuite-timeseries\)/);
      await preview.getByRole('button', { name: 'Store as run' }).click();
      await page.locator('h3', { hasText: 'Runs (4)' }).waitFor();
      const runs = await page.locator('table.runs tbody tr').last().locator('td').allTextContents();
      assert.equal(runs[2], 'rig profile mts-testsuite-timeseries');
      assert.equal(runs[5], '2');
    },
  },
  {
    name: 'virtual rig: the form (preset, effect with parameters, noise, seed) creates a sample',
    async run(page, { url, shot }) {
      await page.goto(`${url}#/rig`);
      await page.selectOption('#rig-preset', 'inertia-track-121');
      await page.fill('#rig-name', 'e2e rig: track 121 with a drive-point mass');
      await page.selectOption('#rig-protocol', 'paper-table3');
      await page.fill('#rig-noise', '0.5');
      await page.fill('#rig-seed', '11');
      await page.check('[data-effect=drive_point_mass]');
      await page.fill('[data-param="drive_point_mass.mr_kg"]', '40');  // g, the catalogue's unit
      await shot(page, 'dashboard-06-rig-form');
      // A bad value is refused in place, before anything is sent.
      await page.fill('#rig-noise', '');
      await page.getByRole('button', { name: 'Run the rig and store the sample' }).click();
      await page.locator('.form-error', { hasText: 'noise' }).waitFor();
      await page.fill('#rig-noise', '0.5');
      await page.getByRole('button', { name: 'Run the rig and store the sample' }).click();
      await page.locator('h2#sample-title', { hasText: 'e2e rig: track 121 with a drive-point mass' }).waitFor();
      assert.match(page.url(), /#\/samples\/19$/);
      await page.locator('.plot-card svg.plot g.series').first().waitFor();
      assert.equal(await page.locator('.plot-card svg.plot g.series').count(), 6);
      const runs = await page.locator('table.runs tbody td').allTextContents();
      assert.equal(runs[3], 'rig');
      await shot(page, 'dashboard-07-rig-sample');
      await page.goto(`${url}#/`);
      await page.locator('#samples tbody tr').nth(18).waitFor();
      assert.equal(await page.locator('#samples tbody tr').count(), 19);
    },
  },
  {
    name: "compare: the paper's Figs. 5-8 overlay rubber and the three HEM types, track lengths, orifices, the plate",
    async run(page, { url, shot }) {
      const expected = {
        5: ['sample 1 (inertia-track-216)', 'sample 3 (track-decoupler)', 'sample 5 (track-decoupler-plate)', 'sample 7 (rubber)'],
        6: ['sample 1 (inertia-track-216)', 'sample 9 (inertia-track-121)', 'sample 11 (inertia-track-76)'],
        7: ['sample 1 (inertia-track-216)', 'sample 13 (orifice-144)', 'sample 15 (orifice-785)'],
        8: ['sample 15 (orifice-785)', 'sample 17 (orifice-785-plate)'],
      };
      await page.goto(`${url}#/compare`);
      for (const [figure, names] of Object.entries(expected)) {
        await page.locator(`[data-figure="${figure}"]`).click();
        const chart = page.locator('.compare-chart svg.plot');
        await chart.locator('title', { hasText: `Fig. ${figure}:` }).first().waitFor({ state: 'attached' });
        const all = await chart.locator('g.legend text').allTextContents();
        const legend = all.filter((l) => !l.startsWith('paper: '));
        const samples = [...new Set(legend.map((l) => l.split(' · ')[0]))];
        assert.deepEqual(samples, names, `Fig. ${figure}`);
        assert.equal(legend.length, names.length * 2, `Fig. ${figure}: 0.1 and 1 mm of each`);
        assert.equal(await chart.locator('g.series:not(.paper) path').count(), names.length * 2);
        if (figure === '5') {
          // The paper's numbers beside the curves, from GET /api/paper/figures: the measured
          // minimum and peak of types 2 and 3 as diamonds, the printed means as levels.
          const served = await (await page.request.get(`${url}api/paper/figures`)).json();
          const fig5 = served.numbers.filter((n) => n.figure === '5');
          assert.equal(await chart.locator('path.paper-mark').count(), fig5.filter((n) => n.frequency_hz !== undefined).length);
          assert.equal(await chart.locator('path.paper-mark').count(), 4);
          const marks = all.filter((l) => l.startsWith('paper: '));
          assert.equal(marks.length, fig5.length);
          assert.ok(marks.includes('paper: type 2 second minimum, 209.29 N/mm at 132 Hz'), marks.join('; '));
          assert.ok(marks.includes('paper: type 3 second peak, 402.38 N/mm at 170 Hz'), marks.join('; '));
          assert.ok(marks.includes('paper: type 1 K∞ (50-200 Hz), 564.08 N/mm'), marks.join('; '));
        } else {
          assert.equal(await chart.locator('path.paper-mark').count(), 0, `Fig. ${figure}: no paper marks`);
        }
        if (figure === '6') {
          await page.locator('.compare-view [role=tab][data-tab="k"]').click();
          await chart.locator('text', { hasText: 'in-phase stiffness k (N/mm)' }).waitFor();
        }
        await shot(page, `dashboard-08-compare-fig${figure}`, page.locator('.compare-main'));
        if (figure === '6') await page.locator('.compare-view [role=tab][data-tab="K"]').click();
      }
      const svgFile = await downloaded(page, () => page.locator('.compare-chart [data-export=svg]').click());
      assert.match(svgFile.text, /Fig\. 8: the disturbing plate/);
    },
  },
  {
    name: 'help: reachable from every page; the docs render; an effect\'s page opens from the Diagnose card',
    async run(page, { url, shot }) {
      // The Help link is in the header of every view.
      for (const hash of ['#/', '#/samples/1', '#/compare', '#/rig', '#/new']) {
        await page.goto(`${url}${hash}`);
        await page.locator('main h2').first().waitFor();
        assert.equal(await page.locator('header nav a[href="#/help"]').count(), 1, hash);
      }
      await page.locator('header nav a[href="#/help"]').click();
      await page.locator('h2#help-title', { hasText: 'Help' }).waitFor();
      assert.equal(await page.locator('header nav a[data-view=help]').getAttribute('aria-current'), 'page');
      const pageLinks = page.locator('ul.help-pages a');
      assert.ok(await pageLinks.count() >= 5, 'method, effects, formats, API, model');
      // One entry per model term the server serves (GET /api/effects), none hand-listed.
      const served = await page.evaluate(async () => (await (await fetch('/api/effects')).json()).effects.length);
      assert.ok(served >= 9, `${served} terms served`);
      assert.equal(await page.locator('ul.help-effects li').count(), served);
      await shot(page, 'dashboard-09-help');

      // Each page of docs/ renders from its Markdown: headings, tables, code, no raw markup.
      for (const [name, heading] of [['diagnosis', /diagnosis/i], ['formats', /File formats/], ['api', /REST API/], ['model', /The model/]]) {
        await page.goto(`${url}#/help/${name}`);
        await page.locator(`[data-help-page="${name}"] h2#help-title`, { hasText: heading }).waitFor();
        const article = page.locator('article.markdown');
        assert.ok(await article.locator('h3').count() >= 2, name);
        assert.ok(await article.locator('table, pre').count() >= 1, name);
        assert.doesNotMatch(await article.textContent(), /\]\(|```|\*\*|undefined/, name);
      }
      await shot(page, 'dashboard-10-help-api', null, { fullPage: false });
      // A link between pages stays inside the dashboard.
      await page.goto(`${url}#/help/api`);
      await page.locator('article.markdown a[href="#/help/formats"]').first().click();
      await page.locator('[data-help-page="formats"]').waitFor();

      // From a sample's Diagnose card: the effects, then one effect's page from the catalogue.
      await page.goto(`${url}#/samples/1`);
      const card = page.locator('section.card:has(> h3:text("Diagnosis: what the model gets wrong"))');
      await card.locator('a.effects-help').click();
      await page.locator('[data-help-page="effects"]').waitFor();
      assert.match(await page.locator('article.markdown').textContent(), /entrained_air/);
      await page.goto(`${url}#/help`);
      await page.locator('ul.help-effects a', { hasText: 'entrained air' }).click();
      const effect = page.locator('[data-help-effect="entrained_air"]');
      await effect.waitFor();
      assert.match(await effect.locator('h2').textContent(), /entrained air/);
      const row = effect.locator('table.effect-params tbody tr').first();
      assert.match(await row.textContent(), /V0_m3.*m³.*cm³/);
      await shot(page, 'dashboard-11-help-effect', effect);

      // The rig form's effects link to the same pages.
      await page.goto(`${url}#/rig`);
      await page.locator('fieldset.effect a[data-effect-help="force_sensor_lag"]').click();
      await page.locator('[data-help-effect="force_sensor_lag"] table.effect-params').waitFor();
      assert.match(await page.locator('[data-help-effect="force_sensor_lag"]').textContent(), /µs/);
    },
  },
  {
    name: 'token: with HEM_API_TOKEN set, a write asks for the token in a dialog and then goes through',
    expectHttpErrors: [{ status: 401, url: /\/api\/samples$/ }],
    async run(page, { startServer, shot }) {
      const server = await startServer({ args: ['--no-demo'], env: { HEM_API_TOKEN: 'e2e-secret' } });
      try {
        await page.goto(`${server.url}#/new`);
        await page.fill('#new-name', 'e2e sample behind a token');
        await page.getByRole('button', { name: 'Create the sample' }).click();
        const dialog = page.getByRole('dialog', { name: 'API token needed' });
        await dialog.waitFor();
        await page.keyboard.type('e2e-secret');
        await shot(page, 'dashboard-09-token-dialog');
        await page.keyboard.press('Enter');
        await page.locator('h2#sample-title', { hasText: 'e2e sample behind a token' }).waitFor();
        assert.match(await page.locator('.view').textContent(), /No runs yet/);
      } finally {
        await server.stop();
      }
    },
  },
];

// The diagnosis (POST /api/samples/{id}/diagnose, a job polled at GET /api/jobs/{id}): on a rig
// sample with a hidden drive-point mass, the report names that effect, shows the gain and the
// before/after plots, and the extended model can be adopted and is then overlaid on the plots;
// the cause links to its help page. Demo samples 1 and 3 with the default rubber part answer
// none and decoupler.

import assert from 'node:assert/strict';

export const scenarios = [
  {
    name: 'diagnosis: a hidden drive-point mass is named, reported with its gain and plots, and adopted',
    async run(page, { url, shot }) {
      const response = await fetch(`${url}api/rig`, {
        method: 'POST',
        headers: { 'Content-Type': 'application/json' },
        body: JSON.stringify({
          preset: 'inertia-track-216', name: 'e2e diagnosis: hidden drive-point mass',
          effects: { drive_point_mass: { mr_kg: 0.05 } }, noise: 0.01, seed: 5,
        }),
      });
      const created = await response.text();
      assert.equal(response.status, 201, created);
      const { sample } = JSON.parse(created);
      await page.goto(`${url}#/samples/${sample.id}`);
      await page.locator('.plot-card svg.plot').waitFor();
      const card = page.locator('section.card:has(> h3:text("Diagnosis: what the model gets wrong"))');
      // The picker's default rubber part is the demo's, tested on a rig without this sample's
      // 50 g: with it the rubber part contradicts a mass on the rig, and the report calls the
      // misfit not attributable. This sample's own data are diagnosed.
      for (const box of await card.locator('.rubber-parts input[type=checkbox]').all()) await box.uncheck();
      await card.getByRole('button', { name: 'Diagnose' }).click();
      await card.locator('p.status', { hasText: /^(Queued|Running)/ }).waitFor({ timeout: 10000 })
        .then(() => shot(page, 'diagnosis-00-progress', card)).catch(() => {});
      // The job runs: its progress shows until the report (or the job's error) replaces it.
      const failed = card.locator('p.status.error');
      await card.locator('.report .cause, p.status.error').first().waitFor({ timeout: 600000 });
      if (await failed.count()) assert.fail(await failed.textContent());
      const cause = card.locator('.report .cause');
      assert.equal(await cause.getAttribute('data-cause'), 'drive_point_mass', await cause.textContent());
      assert.match(await cause.textContent(), /drive-point mass/);
      assert.match(await page.locator('.report .gain').textContent(), /gain ×\d/);
      assert.ok(await page.locator('.report table.ranking tbody tr').count() >= 1);
      // Each candidate's detection limit in these data, beside its ranking.
      assert.match(await page.locator('.report table.ranking thead').textContent(), /named in these data above/);
      // In display units, from the catalogue: the lag's limit in µs, the fitted mass in g ± σ.
      const rankingText = await page.locator('.report table.ranking tbody').textContent();
      assert.match(rankingText, /τ > \d+(\.\d+)? µs/);
      const massRow = await page.locator('.report table.ranking tbody tr:has(a[data-effect-help="drive_point_mass"]) .params').textContent();
      const fitted = massRow.match(/^mr = (\d+\.\d+) ± (\d+\.\d+) g$/);
      assert.ok(fitted, massRow);
      assert.ok(Math.abs(Number(fitted[1]) - 50) < 10, massRow);
      // No SI key or C exponent in what a person reads: the summary, the findings, the notes.
      for (const text of await page.locator('.report .summary, .report .findings li').allTextContents()) {
        assert.doesNotMatch(text, /_(m\d?|kg|n_per_m\d?|ns_per_m|pa_s)\b|\de[+-]\d/, text);
      }
      // The candidate table fits its card at 1366 px, each note on demand.
      const ranking = page.locator('.report table.ranking');
      assert.ok(await ranking.evaluate((t) => t.scrollWidth <= t.closest('.table-wrap').clientWidth + 1),
        'the candidate table is wider than its card');
      assert.ok(await page.locator('.report .findings li').count() >= 1, 'what the model gets wrong');
      assert.doesNotMatch(await page.locator('.report').textContent(), /\[object Object\]|undefined|NaN/);
      const charts = page.locator('.report .chart svg.plot');
      await charts.first().waitFor();
      assert.ok(await charts.count() >= 2, 'before/after and residual plots');
      // The findings numbered as on the plots, and those located in k shaded on each of its
      // three plots (the page's two and the server's residuals).
      assert.equal(await page.locator('.report .findings li .finding-label').first().textContent(), 'F1');
      const { diagnoses } = await (await fetch(`${url}api/samples/${sample.id}/diagnoses`)).json();
      const stored = await (await fetch(`${url}api/diagnoses/${diagnoses.at(-1).id}`)).json();
      const located = stored.findings.filter((f) => f.property === 'k' && Number.isFinite(f.lo_hz) && Number.isFinite(f.hi_hz)).length;
      assert.ok(located >= 1, 'a finding located in k');
      await page.locator('.report [role=tabpanel] svg.plot').nth(2).waitFor();
      assert.equal(await page.locator('.report [role=tabpanel] svg.plot g.span').count(), 3 * located);
      await page.locator('.report').scrollIntoViewIfNeeded();
      await shot(page, 'diagnosis-01-report', card);
      // Adopt the extended model: the plots then overlay it.
      await page.getByRole('button', { name: 'Adopt the extended model' }).click();
      await page.locator('.report .status', { hasText: 'Adopted as model' }).waitFor();
      await page.locator('.plot-note', { hasText: 'Dashed: the model' }).waitFor();
      assert.ok(await page.locator('.plot-card svg.plot g.series path[stroke-dasharray]').count() >= 6);
      await page.locator('.plot-card [role=tab][data-tab="k"]').click();
      await page.locator('.plot-card svg.plot:has(text:text-is("in-phase stiffness k (N/mm)"))').waitFor();
      await shot(page, 'diagnosis-02-adopted-model', page.locator('.plot-card'));
      // The named cause links to its help page, built from the server's catalogue of effects.
      await card.locator('.report .cause a[data-effect-help="drive_point_mass"]').click();
      const help = page.locator('[data-help-effect="drive_point_mass"]');
      await help.waitFor();
      assert.match(await help.locator('table.effect-params').textContent(), /mr_kg/);
      assert.match(await help.textContent(), /high-band k falls/);
    },
  },
  {
    // Issue 13: the demo data hide no effect, and the decoupler samples are decouplers. Each
    // diagnosed as a new user does it: open the sample, keep the default main rubber, click.
    name: 'diagnosis: demo samples with the default rubber part answer none (a track) and decoupler',
    async run(page, { url, shot }) {
      const { samples } = await (await fetch(`${url}api/samples`)).json();
      for (const [name, expected] of [['sample 1 (inertia-track-216)', 'none'],
                                      ['sample 3 (track-decoupler)', 'decoupler']]) {
        const sample = samples.find((s) => s.name === name);
        assert.ok(sample, `demo sample ${name}`);
        await page.goto(`${url}#/samples/${sample.id}`);
        await page.locator('.plot-card svg.plot').waitFor();
        const card = page.locator('section.card:has(> h3:text("Diagnosis: what the model gets wrong"))');
        // One part chosen by default, the first: the demo's sample 7; sample 8 offered beside it.
        const parts = card.locator('.rubber-parts label.check');
        assert.deepEqual(await parts.allTextContents(), [' sample 7 (rubber)', ' sample 8 (rubber)']);
        assert.deepEqual(await card.locator('.rubber-parts input:checked').evaluateAll((b) => b.map((x) => x.value)), ['7']);
        await card.getByRole('button', { name: 'Diagnose' }).click();
        const failed = card.locator('p.status.error');
        await card.locator('.report .cause, p.status.error').first().waitFor({ timeout: 600000 });
        if (await failed.count()) assert.fail(await failed.textContent());
        const cause = card.locator('.report .cause');
        assert.equal(await cause.getAttribute('data-cause'), expected, await cause.textContent());
        // Adopt shows only where there is something to adopt.
        assert.equal(await card.getByRole('button', { name: 'Adopt the extended model' }).count(),
          expected === 'none' ? 0 : 1);
        assert.doesNotMatch(await card.locator('.report').textContent(), /\[object Object\]|undefined|NaN/);
        if (expected === 'none') {
          // The rubber part is compared with this mount's rubber, not forced equal to it.
          assert.match(await card.locator('.report').textContent(), /part-to-part scatter/);
        }
        await shot(page, `diagnosis-demo-${expected}`, card);
      }
    },
  },
];

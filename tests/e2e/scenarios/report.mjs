// The sample's report (GET /api/samples/{id}/report.html): opened from the sample page's Report
// link in a new tab, printed to PDF by chromium as a user's Ctrl+P would (A4, the page's own
// @page margins and running header), and checked in the PDF itself (pdftotext, pdfinfo from
// poppler-utils): at least two pages, the sample's name in every page's header, every section's
// title, every figure whole on one page (its numbered title at its top and its numbered caption
// at its foot on the same page), and in the page under print media: every figure and table row
// shorter than a page (so that break-inside: avoid can keep it whole), plots drawn as SVG paths,
// the inline style allowed by the report's CSP (no console error).

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';

const sectionTitles = ['1 Sample', '2 Provenance of the data', '3 Curves', '4 Fixed points',
  '5 Identification', '6 Diagnosis'];
const pdftotext = (pdf, pageNumber) => execFileSync('pdftotext',
  ['-layout', '-f', String(pageNumber), '-l', String(pageNumber), pdf, '-'], { encoding: 'utf8' });

async function postJson(url, body) {
  const response = await fetch(url, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  const text = await response.text();
  assert.ok(response.ok, `${url}: ${response.status} ${text}`);
  return { body: JSON.parse(text), location: response.headers.get('Location') };
}

export const scenarios = [
  {
    name: 'report: a demo sample\'s report opens from its page and prints to A4 with every section, each figure whole on a page',
    async run(page, { url, out, shot }) {
      const { samples } = await (await fetch(`${url}api/samples?name_contains=inertia-track-216`)).json();
      const sample = samples.find((s) => s.name === 'sample 1 (inertia-track-216)');
      assert.ok(sample, 'demo sample 1');
      // Every section with data: an identification and a short diagnosis (one candidate, no
      // pairs: 1-3 s) of the demo sample.
      await postJson(`${url}api/samples/${sample.id}/identify`, {});
      const { location } = await postJson(`${url}api/samples/${sample.id}/diagnose`,
        { candidates: ['drive_point_mass'], pairs: false });
      for (let job; !job || job.status === 'queued' || job.status === 'running';) {
        await new Promise((r) => { setTimeout(r, 200); });
        job = await (await fetch(new URL(location, url))).json();
        assert.notEqual(job.status, 'failed', JSON.stringify(job.error));
      }

      // The sample page's Report link opens the report in a new tab.
      await page.goto(`${url}#/samples/${sample.id}`);
      const link = page.getByRole('link', { name: 'Report' });
      await link.waitFor();
      assert.equal(await link.getAttribute('target'), '_blank');
      const [report] = await Promise.all([page.context().waitForEvent('page'), link.click()]);
      const problems = [];
      report.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
      report.on('pageerror', (e) => problems.push(e.message));
      await report.waitForLoadState('load');
      assert.equal(new URL(report.url()).pathname, `/api/samples/${sample.id}/report.html`);
      assert.equal(await report.title(), `hem report: ${sample.name}`);
      await shot(report, 'dashboard-report-screen');

      // Under print media: the report's own style applies (the CSP let it), every figure and
      // table row fits in one A4 page's content box at the print width, and every plot is drawn.
      await report.emulateMedia({ media: 'print' });
      const layout = await report.evaluate(() => {
        const mm = 96 / 25.4;
        // A4 with the report's @page margins (17 mm top, 15 mm bottom, 14 mm each side).
        const contentWidth = (210 - 28) * mm, contentHeight = (297 - 32) * mm;
        document.body.style.width = `${contentWidth}px`;  // the print width, for the measures
        const tall = [];
        for (const element of document.querySelectorAll('figure, tr, dl.facts, li')) {
          const box = element.getBoundingClientRect();
          if (box.height > contentHeight) tall.push(`${element.tagName} ${box.height.toFixed(0)} px`);
        }
        const figures = [...document.querySelectorAll('figure')];
        return {
          tall,
          contentHeight,
          breakInside: [...new Set(figures.concat([...document.querySelectorAll('tr')]).map((e) => getComputedStyle(e).breakInside))],
          figures: figures.length,
          drawn: figures.filter((f) => f.querySelectorAll('svg path').length > 0).length,
          spans: document.querySelectorAll('figure svg g.span, figure svg g.flagged').length,
        };
      });
      assert.deepEqual(layout.tall, [], `elements taller than a page (${layout.contentHeight} px)`);
      assert.deepEqual(layout.breakInside, ['avoid'], 'figures and rows never split (the style applied)');
      assert.equal(layout.figures, 7, 'five curves and two residual plots');
      assert.equal(layout.drawn, 7, 'every figure draws its curves as paths');
      await report.emulateMedia({ media: 'screen' });
      await report.evaluate(() => { document.body.style.width = ''; });

      // Printed as Ctrl+P prints it: the page's own size and margins.
      const pdf = join(out, 'dashboard-report.pdf');
      await report.pdf({ path: pdf, preferCSSPageSize: true });
      const info = execFileSync('pdfinfo', [pdf], { encoding: 'utf8' });
      const pages = Number(/^Pages:\s+(\d+)/m.exec(info)[1]);
      assert.ok(pages >= 2, `${pages} pages`);
      assert.match(info, /Page size:\s+59[45](\.\d+)? x 84[12](\.\d+)? pts \(A4\)/);
      const texts = Array.from({ length: pages }, (_, i) => pdftotext(pdf, i + 1));
      texts.forEach((text, i) => {
        const header = text.split('\n').find((line) => line.trim()) || '';
        assert.ok(header.includes(sample.name), `page ${i + 1}'s header names the sample: ${header}`);
        assert.match(header, /hem \d+\.\d+\.\d+ · data as of \d{4}-\d\d-\d\d \d\d:\d\d UTC/);
        assert.match(text, new RegExp(`page ${i + 1} of ${pages}`));
      });
      const all = texts.join('\n');
      assert.match(texts[0], /Sample report: sample 1 \(inertia-track-216\)/);
      for (const title of sectionTitles) assert.ok(all.includes(title), `section ${title} in the PDF`);
      assert.doesNotMatch(all, /Not available/, 'every section has its data');
      assert.match(all, /Cause|No cause named/);
      // Each figure whole on one page: its title (at its top) and its caption (at its foot).
      for (let n = 1; n <= layout.figures; n += 1) {
        const top = texts.findIndex((t) => t.includes(`Fig. ${n}:`));
        const foot = texts.findIndex((t) => t.includes(`Fig. ${n}.`));
        assert.ok(top >= 0 && foot >= 0, `Fig. ${n} in the PDF`);
        assert.equal(top, foot, `Fig. ${n} starts on page ${top + 1} and ends on page ${foot + 1}`);
      }
      assert.deepEqual(problems, [], 'the report page logs no error (a CSP refusal would)');
      await report.close();
    },
  },
];

// A fresh browser context and page per scenario, watching the console: any console error or
// uncaught page error fails the scenario, except the HTTP errors the scenario says it causes on
// purpose (the browser logs a 4xx answer as "Failed to load resource"), and each of those must
// then occur.

import assert from 'node:assert/strict';
import { join } from 'node:path';

export async function withPage(browser, { out, name, expectHttpErrors = [] }, scenario) {
  const context = await browser.newContext({ viewport: { width: 1366, height: 768 }, acceptDownloads: true });
  const page = await context.newPage();
  page.setDefaultTimeout(60000);
  const problems = [];
  const expected = expectHttpErrors.map((e) => ({ ...e, seen: 0 }));
  page.on('console', (message) => {
    if (message.type() !== 'error') return;
    const url = message.location().url || '';
    const match = expected.find((e) => message.text().includes(`status of ${e.status}`) && e.url.test(url));
    if (match) match.seen += 1;
    else problems.push(`console error: ${message.text()} (${url})`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  try {
    await scenario(page);
  } catch (error) {
    await page.screenshot({ path: join(out, `${name}-FAILED.png`), fullPage: true }).catch(() => {});
    throw error;
  } finally {
    await context.close();
  }
  assert.deepEqual(problems, [], 'the browser console must stay free of errors');
  for (const e of expected) {
    assert.equal(e.seen, 1, `expected one HTTP ${e.status} for ${e.url}, saw ${e.seen}`);
  }
}

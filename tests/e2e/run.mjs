#!/usr/bin/env node
// End-to-end tests of the hem dashboard in Debian's chromium (playwright-core, headless). Starts
// `hem serve` on a free port with a fresh database (the demo data), runs the scenarios, saves
// screenshots, fails on any browser console error, stops the server.
//
//   node tests/e2e/run.mjs [--group dashboard|diagnosis|report|all] [--hem build/release/hem]
//                          [--web web] [--out build/e2e] [--chromium /usr/bin/chromium]

import { existsSync, mkdirSync, readdirSync, rmSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { dirname, join, resolve } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';

import { withPage } from './lib/page-guard.mjs';
import { startServer } from './lib/server.mjs';
import { scenarios as dashboard } from './scenarios/dashboard.mjs';
import { scenarios as diagnosis } from './scenarios/diagnosis.mjs';
import { scenarios as report } from './scenarios/report.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, '../..');
const { values: options } = parseArgs({
  options: {
    group: { type: 'string', default: 'all' },
    hem: { type: 'string', default: join(root, 'build/release/hem') },
    web: { type: 'string', default: join(root, 'web') },
    out: { type: 'string', default: join(root, 'build/e2e') },
    chromium: { type: 'string', default: '/usr/bin/chromium' },
  },
});
// The report's scenario runs with the dashboard's (one server's demo data for both); --group
// report runs it alone.
const groups = { dashboard: [...dashboard, ...report], diagnosis };
const chosen = options.group === 'all' ? Object.keys(groups) : [options.group];
if (options.group === 'report') groups.report = report;
if (!chosen.every((g) => groups[g])) throw new Error(`--group must be dashboard, diagnosis, report or all, not ${options.group}`);
if (!existsSync(join(here, 'node_modules/playwright-core'))) {
  throw new Error('tests/e2e/node_modules is missing: run scripts/setup.sh --tests');
}
const { chromium } = await import('playwright-core');

// This run's screenshots replace the group's earlier ones (the other group may run alongside).
mkdirSync(options.out, { recursive: true });
for (const file of readdirSync(options.out)) {
  if (chosen.some((g) => file.startsWith(`${g}-`)) && file.endsWith('.png')) rmSync(join(options.out, file));
}

let server, browser;
const context = {
  get url() { return server.url; },
  out: options.out,
  fixture: (name) => readFile(join(here, 'fixtures', name), 'utf8'),
  // Another server, for a scenario that needs other options (the caller stops it).
  startServer: (more) => startServer({ binary: resolve(options.hem), web: resolve(options.web), ...more }),
  async shot(page, name, locator = null, { fullPage = false } = {}) {
    const path = join(options.out, `${name}.png`);
    if (locator) await locator.screenshot({ path });
    else await page.screenshot({ path, fullPage });
  },
};

describe(`hem dashboard end to end (${chosen.join(', ')})`, { concurrency: 1 }, () => {
  before(async () => {
    server = await startServer({ binary: resolve(options.hem), web: resolve(options.web) });
    browser = await chromium.launch({ executablePath: options.chromium, headless: true, args: ['--no-sandbox', '--disable-dev-shm-usage'] });
  });
  after(async () => {
    await browser?.close();
    await server?.stop();
  });
  for (const group of chosen) {
    for (const scenario of groups[group]) {
      test(scenario.name, { timeout: 900000 }, () => withPage(browser, {
        out: options.out, name: `${group}-${scenario.name.split(':')[0].replace(/\W+/g, '-')}`,
        expectHttpErrors: scenario.expectHttpErrors,
      }, (page) => scenario.run(page, context)));
    }
  }
});

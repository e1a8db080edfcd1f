// The home page of the dashboard in Debian's Chromium (headless, playwright-core of tests/e2e):
// the time from navigation to the sample list's first row, interactive, on a lab's database
// and on the demo's, the median of 7 loads each (HEM_BENCH_BROWSER_LOADS) in a fresh context (no
// cache). Run by bench_lab:
//   node tests/bench/home_page_time.mjs LAB_URL DEMO_URL

import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(here, '../e2e/package.json'));
const { chromium } = require('playwright-core');

const [lab, demo] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-gpu'],
});

const loads = Number(process.env.HEM_BENCH_BROWSER_LOADS) > 0 ? Number(process.env.HEM_BENCH_BROWSER_LOADS) : 7;

async function interactiveMs(url) {
  const times = [];
  for (let i = 0; i < loads; i += 1) {
    const context = await browser.newContext({ viewport: { width: 1366, height: 768 } });
    const page = await context.newPage();
    await page.addInitScript(() => sessionStorage.clear());
    const start = Date.now();
    await page.goto(url);
    await page.locator('#samples tbody tr a').first().waitFor({ timeout: 60000 });
    times.push(Date.now() - start);
    await context.close();
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(times.length / 2)];
}

try {
  const labMs = await interactiveMs(lab);
  const demoMs = await interactiveMs(demo);
  console.log(`  home page interactive in Chromium (median of ${loads}): lab ${labMs} ms vs demo ${demoMs} ms `
    + `(target <= 1000 ms): ${labMs <= 1000 ? 'met' : 'NOT met'}`);
} finally {
  await browser.close();
}

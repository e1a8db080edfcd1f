// Starts `hem serve` on a free port with a fresh database (seeded with the demo data on start,
// unless args has --no-demo; returns when they are made) and stops it again.

import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export async function startServer({ binary, web, args = [], env = {}, timeoutMs = 120000 }) {
  const dir = mkdtempSync(join(tmpdir(), 'hem-e2e-'));
  const child = spawn(binary, ['serve', '--port', '0', '--db', join(dir, 'hem.sqlite'), '--web', web, ...args], {
    stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, ...env },
  });
  let log = '';
  child.stdout.on('data', (chunk) => { log += chunk; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`hem serve did not start in ${timeoutMs} ms:\n${log}`)), timeoutMs);
    let err = '';
    child.stderr.on('data', (chunk) => {
      err += chunk;
      log += chunk;
      const match = /listening on (http:\/\/[^/\s]+\/)/.exec(err);
      if (match) { clearTimeout(timer); resolve(match[1]); }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`hem serve exited (${code}):\n${log}`)); });
  });
  // The server answers at once and makes the demo data in the background: the scenarios start
  // when health no longer reports them being made.
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    try {
      const response = await fetch(`${url}api/health`);
      if (response.ok && !(await response.json()).seeding) break;
    } catch { /* not yet */ }
    if (Date.now() > deadline) throw new Error(`GET /api/health did not answer:\n${log}`);
    await new Promise((r) => { setTimeout(r, 200); });
  }
  return {
    url,
    log: () => log,
    async stop() {
      if (child.exitCode === null) {
        const exited = new Promise((r) => { child.once('exit', r); });
        child.kill('SIGTERM');
        const timer = setTimeout(() => child.kill('SIGKILL'), 5000);
        await exited;
        clearTimeout(timer);
      }
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

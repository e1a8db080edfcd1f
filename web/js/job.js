// Polls a server job (GET /api/jobs/{id}) until it is done or failed, reporting its progress.

import { ApiError, getJson } from './api.js';

const sleep = (ms) => new Promise((resolve) => { setTimeout(resolve, ms); });

// onProgress(job) after every poll; resolves with the finished job, rejects with an ApiError
// carrying the job's error when it failed.
export async function waitForJob(url, onProgress, { interval = 400 } = {}) {
  for (;;) {
    const job = await getJson(url);
    onProgress(job);
    if (job.status === 'done') return job;
    if (job.status === 'failed') {
      const error = job.error || { code: 'failed', message: 'the job failed' };
      throw new ApiError(200, error.code, error.message);
    }
    await sleep(interval);
  }
}

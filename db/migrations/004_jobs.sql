-- Long work a client polls (POST /api/samples/{id}/diagnose): one row a job, so that a job's id
-- is never given twice (AUTOINCREMENT: not even after its row is pruned, or across restarts)
-- and a job that was running when the server died reads 'failed' ('interrupted') after it,
-- instead of being unknown. Progress and stage of a running job are the server's, in memory;
-- the row has them as they were at its last change of status.

CREATE TABLE jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
  kind TEXT NOT NULL CHECK (kind IN ('diagnosis')),
  status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed')),
  progress REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
  stage TEXT NOT NULL DEFAULT '',
  -- What the job stored, when done; kept when that diagnosis goes.
  diagnosis_id INTEGER REFERENCES diagnoses (id) ON DELETE SET NULL,
  -- When failed: the API's error code ('interrupted', 'cancelled', 'invalid_input', ...) and
  -- message.
  error_code TEXT NOT NULL DEFAULT '',
  error_message TEXT NOT NULL DEFAULT '',
  created_at_unix_ms INTEGER NOT NULL,
  updated_at_unix_ms INTEGER NOT NULL
);
CREATE INDEX jobs_by_sample ON jobs (sample_id);
CREATE INDEX jobs_by_status ON jobs (status);

-- Samples and what was measured on them. SI units; the unit is in every column name.
-- Times are Unix milliseconds (UTC). Foreign keys cascade, so deleting a sample deletes all that
-- was measured or computed on it.

CREATE TABLE samples (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL CHECK (length(name) > 0),
  -- An id of hem::MountKind (presets.hpp), e.g. 'inertia_track'.
  kind TEXT NOT NULL CHECK (kind IN ('rubber', 'inertia_track', 'orifice', 'orifice_plate',
                                     'track_decoupler', 'track_decoupler_plate')),
  notes TEXT NOT NULL DEFAULT '',
  -- Known geometry and fluid as hem-params v1 fields; NULL = not given.
  kr_n_per_m REAL, br_ns_per_m REAL, mr_kg REAL, Ap_m2 REAL, Ku_n_per_m5 REAL, Kl_n_per_m5 REAL,
  Ai_m2 REAL, li_m REAL, di_m REAL, rho_kg_per_m3 REAL, mu_pa_s REAL, Df REAL, xi_d REAL,
  -- The hem-params "effects" object as the caller's JSON text ('' = none).
  effects_json TEXT NOT NULL DEFAULT '',
  created_at_unix_ms INTEGER NOT NULL,
  updated_at_unix_ms INTEGER NOT NULL
);

CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
  protocol TEXT NOT NULL DEFAULT '',  -- 'paper-table3', 'case1', ...; '' = not known
  source TEXT NOT NULL CHECK (source IN ('upload', 'rig')),
  format TEXT NOT NULL DEFAULT '',    -- 'hem-timeseries v1' or 'hem-frf v1'
  file_name TEXT NOT NULL DEFAULT '',
  -- SHA-256 of the original file's bytes, 64 lower-case hex digits.
  file_sha256 TEXT NOT NULL CHECK (length(file_sha256) = 64 AND file_sha256 NOT GLOB '*[^0-9a-f]*'),
  file_size_bytes INTEGER NOT NULL CHECK (file_size_bytes >= 0),
  created_at_unix_ms INTEGER NOT NULL
);
CREATE INDEX runs_by_sample ON runs (sample_id);

-- The file's "# key: value" comment lines.
CREATE TABLE run_metadata (
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  key TEXT NOT NULL CHECK (length(key) > 0),
  value TEXT NOT NULL,
  PRIMARY KEY (run_id, key)
) WITHOUT ROWID;

-- One sine dwell: its dynamic stiffness K* = k + j k' and, for time-signal uploads, the signals
-- as little-endian IEEE-754 float64 arrays of sample_count values each (exact, so that reducing
-- the stored signals gives the same K* as reducing the file).
CREATE TABLE dwells (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),  -- order in the run's file
  amplitude_m REAL NOT NULL CHECK (amplitude_m > 0),
  frequency_hz REAL NOT NULL CHECK (frequency_hz > 0),
  k_n_per_m REAL NOT NULL,
  k2_n_per_m REAL NOT NULL,
  k_uncertainty_n_per_m REAL CHECK (k_uncertainty_n_per_m >= 0),
  k2_uncertainty_n_per_m REAL CHECK (k2_uncertainty_n_per_m >= 0),
  thd REAL CHECK (thd >= 0),
  n_periods REAL CHECK (n_periods >= 0),
  flags TEXT NOT NULL DEFAULT '',  -- quality flags (signal.hpp), comma-separated
  first_line INTEGER NOT NULL DEFAULT 0,  -- 1-based line of the dwell in its file, 0 = none
  sample_count INTEGER NOT NULL DEFAULT 0 CHECK (sample_count >= 0),
  time_s BLOB CHECK (time_s IS NULL OR length(time_s) = 8 * sample_count),
  displacement_m BLOB CHECK (displacement_m IS NULL OR length(displacement_m) = 8 * sample_count),
  force_n BLOB CHECK (force_n IS NULL OR length(force_n) = 8 * sample_count),
  CHECK ((time_s IS NULL) = (displacement_m IS NULL) AND (time_s IS NULL) = (force_n IS NULL)),
  UNIQUE (run_id, position)
);

-- Further columns of a hem-frf point (FrfPoint::extra), by column name.
CREATE TABLE dwell_extras (
  dwell_id INTEGER NOT NULL REFERENCES dwells (id) ON DELETE CASCADE,
  name TEXT NOT NULL CHECK (length(name) > 0),
  value REAL NOT NULL,
  PRIMARY KEY (dwell_id, name)
) WITHOUT ROWID;

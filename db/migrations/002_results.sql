-- What was computed from a sample's runs: result documents as the caller's JSON text (the
-- server's identify / diagnose JSON, interfaces.md section 3), and models as hem-params text.

CREATE TABLE identifications (
  id INTEGER PRIMARY KEY,
  sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
  method TEXT NOT NULL CHECK (length(method) > 0),  -- e.g. 'pim', 'pim+global-fit'
  result_json TEXT NOT NULL,
  created_at_unix_ms INTEGER NOT NULL
);
CREATE INDEX identifications_by_sample ON identifications (sample_id);

CREATE TABLE models (
  id INTEGER PRIMARY KEY,
  sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
  -- The identification the model came from, if any; kept when that identification goes.
  identification_id INTEGER REFERENCES identifications (id) ON DELETE SET NULL,
  label TEXT NOT NULL CHECK (length(label) > 0),
  params_json TEXT NOT NULL,  -- hem-params v1, effects included
  created_at_unix_ms INTEGER NOT NULL
);
CREATE INDEX models_by_sample ON models (sample_id);
CREATE INDEX models_by_identification ON models (identification_id);

CREATE TABLE diagnoses (
  id INTEGER PRIMARY KEY,
  sample_id INTEGER NOT NULL REFERENCES samples (id) ON DELETE CASCADE,
  model_id INTEGER REFERENCES models (id) ON DELETE SET NULL,
  cause TEXT NOT NULL CHECK (length(cause) > 0),  -- an effect id of effects.md, or 'none'
  result_json TEXT NOT NULL,
  created_at_unix_ms INTEGER NOT NULL
);
CREATE INDEX diagnoses_by_sample ON diagnoses (sample_id);
CREATE INDEX diagnoses_by_model ON diagnoses (model_id);

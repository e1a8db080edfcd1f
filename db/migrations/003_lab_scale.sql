-- hem: foreign_keys off
-- A lab's years in one store: lists that page through an index, and dwells whose times are
-- packed (1 byte a sample instead of 8, exactly).
--
-- The first line above asks migrate() to run this file with foreign keys off (SQLite's
-- procedure for rebuilding a table: DROP TABLE dwells would otherwise cascade to dwell_extras);
-- migrate() checks the foreign keys before it commits.

-- ---- samples: what the list shows and sorts by, kept by triggers ------------------------------

-- The list's run count and last change were subqueries per sample: every page computed them
-- for every sample to sort by last change. Now they are columns, each with an index.
ALTER TABLE samples ADD COLUMN run_count INTEGER NOT NULL DEFAULT 0;
-- The latest of: the sample's update, its runs, identifications, models and diagnoses.
ALTER TABLE samples ADD COLUMN last_change_at_unix_ms INTEGER NOT NULL DEFAULT 0;

UPDATE samples SET
  run_count = (SELECT COUNT(*) FROM runs WHERE sample_id = samples.id),
  last_change_at_unix_ms = MAX(updated_at_unix_ms,
    COALESCE((SELECT MAX(created_at_unix_ms) FROM runs WHERE sample_id = samples.id), 0),
    COALESCE((SELECT MAX(created_at_unix_ms) FROM identifications WHERE sample_id = samples.id), 0),
    COALESCE((SELECT MAX(created_at_unix_ms) FROM models WHERE sample_id = samples.id), 0),
    COALESCE((SELECT MAX(created_at_unix_ms) FROM diagnoses WHERE sample_id = samples.id), 0));

CREATE TRIGGER samples_last_change_on_insert AFTER INSERT ON samples BEGIN
  UPDATE samples SET last_change_at_unix_ms = MAX(NEW.updated_at_unix_ms, NEW.created_at_unix_ms)
  WHERE id = NEW.id;
END;
CREATE TRIGGER samples_last_change_on_update AFTER UPDATE OF updated_at_unix_ms ON samples BEGIN
  UPDATE samples SET last_change_at_unix_ms = MAX(last_change_at_unix_ms, NEW.updated_at_unix_ms)
  WHERE id = NEW.id;
END;
CREATE TRIGGER runs_counted_on_insert AFTER INSERT ON runs BEGIN
  UPDATE samples SET run_count = run_count + 1,
    last_change_at_unix_ms = MAX(last_change_at_unix_ms, NEW.created_at_unix_ms)
  WHERE id = NEW.sample_id;
END;
CREATE TRIGGER runs_counted_on_delete AFTER DELETE ON runs BEGIN
  UPDATE samples SET run_count = run_count - 1 WHERE id = OLD.sample_id;
END;
CREATE TRIGGER identifications_change_sample AFTER INSERT ON identifications BEGIN
  UPDATE samples SET last_change_at_unix_ms = MAX(last_change_at_unix_ms, NEW.created_at_unix_ms)
  WHERE id = NEW.sample_id;
END;
CREATE TRIGGER models_change_sample AFTER INSERT ON models BEGIN
  UPDATE samples SET last_change_at_unix_ms = MAX(last_change_at_unix_ms, NEW.created_at_unix_ms)
  WHERE id = NEW.sample_id;
END;
CREATE TRIGGER diagnoses_change_sample AFTER INSERT ON diagnoses BEGIN
  UPDATE samples SET last_change_at_unix_ms = MAX(last_change_at_unix_ms, NEW.created_at_unix_ms)
  WHERE id = NEW.sample_id;
END;

-- One index per sort of the list (the id is the rowid, and the tie-break of every sort), one
-- for the kind filter under the dashboard's sort (last change), one for "with runs".
CREATE INDEX samples_by_name ON samples (name, id);
CREATE INDEX samples_by_created ON samples (created_at_unix_ms, id);
CREATE INDEX samples_by_last_change ON samples (last_change_at_unix_ms, id);
CREATE INDEX samples_by_kind ON samples (kind, last_change_at_unix_ms, id);
CREATE INDEX samples_by_run_count ON samples (run_count);

-- "Name contains": a trigram index of the names (FTS5), so that a search of three or more
-- characters looks up the names it matches instead of reading every name. It holds no copy of
-- the names (content=samples), only their trigrams; the triggers keep it in step.
CREATE VIRTUAL TABLE samples_name_search USING fts5(
  name, content = 'samples', content_rowid = 'id', tokenize = 'trigram');
INSERT INTO samples_name_search (rowid, name) SELECT id, name FROM samples;
CREATE TRIGGER samples_name_search_on_insert AFTER INSERT ON samples BEGIN
  INSERT INTO samples_name_search (rowid, name) VALUES (NEW.id, NEW.name);
END;
CREATE TRIGGER samples_name_search_on_delete AFTER DELETE ON samples BEGIN
  INSERT INTO samples_name_search (samples_name_search, rowid, name)
  VALUES ('delete', OLD.id, OLD.name);
END;
CREATE TRIGGER samples_name_search_on_update AFTER UPDATE OF name ON samples BEGIN
  INSERT INTO samples_name_search (samples_name_search, rowid, name)
  VALUES ('delete', OLD.id, OLD.name);
  INSERT INTO samples_name_search (rowid, name) VALUES (NEW.id, NEW.name);
END;

-- ---- dwells: the times packed ------------------------------------------------------------------

-- A rig samples uniformly: its times, packed as the second difference of their bit patterns
-- (time_codec.hpp), take about 1 byte a sample instead of 8, exactly. time_s_packed holds
-- them; time_s (float64) stays for records that pack no smaller. This migration copies the
-- blobs; the data step of migrate() (migration_steps.cpp) then packs each one.
CREATE TABLE dwells_with_packed_times (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  position INTEGER NOT NULL CHECK (position >= 0),
  amplitude_m REAL NOT NULL CHECK (amplitude_m > 0),
  frequency_hz REAL NOT NULL CHECK (frequency_hz > 0),
  k_n_per_m REAL NOT NULL,
  k2_n_per_m REAL NOT NULL,
  k_uncertainty_n_per_m REAL CHECK (k_uncertainty_n_per_m >= 0),
  k2_uncertainty_n_per_m REAL CHECK (k2_uncertainty_n_per_m >= 0),
  thd REAL CHECK (thd >= 0),
  n_periods REAL CHECK (n_periods >= 0),
  flags TEXT NOT NULL DEFAULT '',
  first_line INTEGER NOT NULL DEFAULT 0,
  sample_count INTEGER NOT NULL DEFAULT 0 CHECK (sample_count >= 0),
  time_s BLOB CHECK (time_s IS NULL OR length(time_s) = 8 * sample_count),
  displacement_m BLOB CHECK (displacement_m IS NULL OR length(displacement_m) = 8 * sample_count),
  force_n BLOB CHECK (force_n IS NULL OR length(force_n) = 8 * sample_count),
  time_s_packed BLOB,
  CHECK ((displacement_m IS NULL) = (force_n IS NULL)),
  -- No signals: no times; signals: their times in exactly one of the two forms.
  CHECK (CASE WHEN displacement_m IS NULL THEN time_s IS NULL AND time_s_packed IS NULL
              ELSE (time_s IS NULL) <> (time_s_packed IS NULL) END),
  UNIQUE (run_id, position)
);
INSERT INTO dwells_with_packed_times (id, run_id, position, amplitude_m, frequency_hz,
    k_n_per_m, k2_n_per_m, k_uncertainty_n_per_m, k2_uncertainty_n_per_m, thd, n_periods, flags,
    first_line, sample_count, time_s, displacement_m, force_n)
  SELECT id, run_id, position, amplitude_m, frequency_hz, k_n_per_m, k2_n_per_m,
    k_uncertainty_n_per_m, k2_uncertainty_n_per_m, thd, n_periods, flags, first_line,
    sample_count, time_s, displacement_m, force_n FROM dwells;
DROP TABLE dwells;
ALTER TABLE dwells_with_packed_times RENAME TO dwells;

-- A lab's rig profiles (docs/formats.md, "Rig profiles"): how to read the files its rigs'
-- software writes, by name. The profile is the server's JSON text, checked before it is stored;
-- hem's built-in profiles are in the code (core/src/io/builtin_rig_profiles.cpp), not here, so
-- that a newer hem's improve without a migration and a lab's own never shadow them.

CREATE TABLE rig_profiles (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK (length(name) BETWEEN 1 AND 64),
  profile_json TEXT NOT NULL CHECK (length(profile_json) > 0),
  created_at_unix_ms INTEGER NOT NULL,
  updated_at_unix_ms INTEGER NOT NULL
);

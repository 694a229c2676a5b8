// The SQL of every schema version the Store has written, oldest first. The
// Store creates the newest and migrates older files on open; tests build
// fixture databases of the old versions from this text. Never edit a released
// version's SQL: add a version and a migration step instead.
#pragma once

#include <string_view>

namespace topomatch::storage::schema {

/// Version 1: models and descriptors ("topo", "d2") only; no metadata column,
/// no stored mesh bytes, no precomputed signature.
inline constexpr std::string_view v1 = R"sql(
CREATE TABLE models(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  label TEXT,
  format TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE,
  vertices INTEGER NOT NULL,
  faces INTEGER NOT NULL,
  report BLOB NOT NULL,
  created TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TABLE descriptors(
  model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,
  method TEXT NOT NULL,
  format_version INTEGER NOT NULL,
  blob BLOB NOT NULL,
  UNIQUE(model_id, method)
);
PRAGMA user_version = 1;
)sql";

/// Version 2, as a fresh database got it: v1 plus free-form
/// metadata, a label index for the paged label filter, the uploaded mesh bytes
/// (for reindex) and the `ranking` table: per model exactly what the snapshot
/// loads (the Signature and a copy of the D2 histogram), derived from the
/// descriptors in the same transaction. It is its own small table so that
/// start-up reads ~2 KB per model sequentially instead of walking the large
/// topo blobs; 16 KiB pages keep a topo blob (~4 KB at 20 points) off overflow
/// chains.
inline constexpr std::string_view v2 = R"sql(
CREATE TABLE models(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  label TEXT,
  format TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE,
  vertices INTEGER NOT NULL,
  faces INTEGER NOT NULL,
  report BLOB NOT NULL,
  created TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  metadata TEXT NOT NULL DEFAULT ''
);
CREATE INDEX models_label ON models(label, id);
CREATE TABLE descriptors(
  model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,
  method TEXT NOT NULL,
  format_version INTEGER NOT NULL,
  blob BLOB NOT NULL,
  UNIQUE(model_id, method)
);
CREATE TABLE meshes(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  bytes BLOB NOT NULL
);
CREATE TABLE ranking(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  format_version INTEGER NOT NULL,
  signature BLOB NOT NULL,
  d2 BLOB
);
PRAGMA user_version = 2;
)sql";

/// v1 -> v2 in SQL; the Store then fills `ranking` from the stored "topo" and
/// "d2" blobs in the same transaction.
inline constexpr std::string_view migrate_v1_to_v2 = R"sql(
ALTER TABLE models ADD COLUMN metadata TEXT NOT NULL DEFAULT '';
CREATE INDEX models_label ON models(label, id);
CREATE TABLE meshes(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  bytes BLOB NOT NULL
);
CREATE TABLE ranking(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  format_version INTEGER NOT NULL,
  signature BLOB NOT NULL,
  d2 BLOB
);
PRAGMA user_version = 2;
)sql";

/// Version 3, as a fresh database got it: v2 plus, in `ranking`,
/// the spectral method's signature and the ShapeDNA eigenvalues of every
/// model (NULL until a model has them: databases migrated from v2 get them
/// from `reindex`).
inline constexpr std::string_view v3 = R"sql(
CREATE TABLE models(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  label TEXT,
  format TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE,
  vertices INTEGER NOT NULL,
  faces INTEGER NOT NULL,
  report BLOB NOT NULL,
  created TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  metadata TEXT NOT NULL DEFAULT ''
);
CREATE INDEX models_label ON models(label, id);
CREATE TABLE descriptors(
  model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,
  method TEXT NOT NULL,
  format_version INTEGER NOT NULL,
  blob BLOB NOT NULL,
  UNIQUE(model_id, method)
);
CREATE TABLE meshes(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  bytes BLOB NOT NULL
);
CREATE TABLE ranking(
  model_id INTEGER PRIMARY KEY REFERENCES models(id) ON DELETE CASCADE,
  format_version INTEGER NOT NULL,
  signature BLOB NOT NULL,
  d2 BLOB,
  spectral BLOB,
  shapedna BLOB
);
PRAGMA user_version = 3;
)sql";

/// v2 -> v3 in SQL: the new columns start empty.
inline constexpr std::string_view migrate_v2_to_v3 = R"sql(
ALTER TABLE ranking ADD COLUMN spectral BLOB;
ALTER TABLE ranking ADD COLUMN shapedna BLOB;
PRAGMA user_version = 3;
)sql";

/// What v4 adds to v3, shared by a fresh database and the migration: the
/// codec of each stored mesh ('raw', or 'zstd' for the rows written since),
/// the change log that lets every process serving the file follow the
/// ingests and deletes of the others (Index::follow), and the count of
/// descriptors per options head (blob.hpp: the first 38 bytes of a topo
/// blob, 28 of a spectral one), which is what Store::collection_options
/// reads at start instead of every blob. Triggers keep both, so no writer
/// can forget to: a ranking row written or rewritten is a 'put', a model
/// deleted is a 'remove'. The Store turns recursive_triggers on, so that an
/// INSERT OR REPLACE counts the row it replaces out of descriptor_heads.
inline constexpr std::string_view v4_additions = R"sql(
CREATE TABLE changes(
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  model_id INTEGER NOT NULL,
  op TEXT NOT NULL CHECK (op IN ('put', 'remove'))
);
CREATE TRIGGER changes_ranking_insert AFTER INSERT ON ranking BEGIN
  INSERT INTO changes(model_id, op) VALUES (new.model_id, 'put');
END;
CREATE TRIGGER changes_ranking_update AFTER UPDATE ON ranking BEGIN
  INSERT INTO changes(model_id, op) VALUES (new.model_id, 'put');
END;
CREATE TRIGGER changes_model_delete AFTER DELETE ON models BEGIN
  INSERT INTO changes(model_id, op) VALUES (old.id, 'remove');
END;
CREATE TABLE descriptor_heads(
  method TEXT NOT NULL,
  head BLOB NOT NULL,
  format_version INTEGER NOT NULL,
  models INTEGER NOT NULL,
  first_model INTEGER NOT NULL,
  PRIMARY KEY(method, head, format_version)
);
INSERT INTO descriptor_heads
  SELECT method, substr(blob, 1, CASE method WHEN 'topo' THEN 38 ELSE 28 END), format_version, count(*), min(model_id)
  FROM descriptors WHERE method IN ('topo', 'spectral') GROUP BY 1, 2, 3;
CREATE TRIGGER descriptor_heads_insert AFTER INSERT ON descriptors WHEN new.method IN ('topo', 'spectral') BEGIN
  INSERT INTO descriptor_heads VALUES (new.method, substr(new.blob, 1, CASE new.method WHEN 'topo' THEN 38 ELSE 28 END),
                                       new.format_version, 1, new.model_id)
    ON CONFLICT(method, head, format_version) DO UPDATE SET models = models + 1;
END;
CREATE TRIGGER descriptor_heads_delete AFTER DELETE ON descriptors WHEN old.method IN ('topo', 'spectral') BEGIN
  UPDATE descriptor_heads SET models = models - 1
    WHERE method = old.method AND format_version = old.format_version
      AND head = substr(old.blob, 1, CASE old.method WHEN 'topo' THEN 38 ELSE 28 END);
  DELETE FROM descriptor_heads WHERE models <= 0;
END;
PRAGMA user_version = 4;
)sql";

/// Version 4: v3, meshes.codec, and the change log.
inline constexpr std::string_view v4_meshes_codec = R"sql(
ALTER TABLE meshes ADD COLUMN codec TEXT NOT NULL DEFAULT 'raw';
)sql";

/// Version 5 (current): v4 and a bound on the change log. Readers follow
/// the log (Index::follow) a second at a time, so only its recent end is ever
/// read; a trigger keeps the last `change_log_kept` entries and drops older
/// ones as new ones arrive, which bounds the table whoever writes. A reader
/// that falls further behind than that sees a gap in the sequence numbers and
/// reloads instead.
inline constexpr std::string_view v5_change_log_bound = R"sql(
CREATE TRIGGER changes_bound AFTER INSERT ON changes BEGIN
  DELETE FROM changes WHERE seq <= new.seq - 100000;
END;
DELETE FROM changes WHERE seq <= (SELECT max(seq) FROM changes) - 100000;
PRAGMA user_version = 5;
)sql";
/// Entries the change log keeps (the constant in v5_change_log_bound).
inline constexpr long long change_log_kept = 100000;

}  // namespace topomatch::storage::schema

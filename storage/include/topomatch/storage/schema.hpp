// The database schema: version 1 and the ordered steps that take it to each
// later version. A new database is version 1 with every step applied; an
// older file gets the steps it lacks, in order, in one transaction (Store).
// Tests build fixture databases of any old version the same way
// (sql_up_to). Never edit a released step: add a version and a step instead.
#pragma once

#include <array>
#include <string>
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

/// The step to `version` from the one before; its SQL ends by setting
/// PRAGMA user_version = version.
struct Migration {
  int version;
  std::string_view sql;
};

/// To 2: free-form metadata, a label index for the paged label filter, the
/// uploaded mesh bytes (for reindex) and the `ranking` table: per model
/// exactly what the snapshot loads (the Signature and a copy of the D2
/// histogram), derived from the descriptors in the same transaction (the
/// Store fills it from the stored "topo" and "d2" blobs of a version 1 file).
/// It is its own small table so that start-up reads ~2 KB per model
/// sequentially instead of walking the large topo blobs; 16 KiB pages keep a
/// topo blob (~4 KB at 20 points) off overflow chains.
inline constexpr std::string_view to_v2 = R"sql(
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

/// To 3: in `ranking`, the spectral method's signature and the ShapeDNA
/// eigenvalues of every model (NULL until a model has them: databases
/// migrated from version 2 get them from `reindex`).
inline constexpr std::string_view to_v3 = R"sql(
ALTER TABLE ranking ADD COLUMN spectral BLOB;
ALTER TABLE ranking ADD COLUMN shapedna BLOB;
PRAGMA user_version = 3;
)sql";

/// To 4: the codec of each stored mesh ('raw', or 'zstd' for the rows
/// written since), the change log that lets every process serving the file
/// follow the ingests and deletes of the others (Index::follow), and the
/// count of descriptors per options head (blob.hpp: the first 38 bytes of a
/// topo blob, 28 of a spectral one), which is what Store::collection_options
/// reads at start instead of every blob. Triggers keep both, so no writer can
/// forget to: a ranking row written or rewritten is a 'put', a model deleted
/// is a 'remove'. The Store turns recursive_triggers on, so that an INSERT OR
/// REPLACE counts the row it replaces out of descriptor_heads.
inline constexpr std::string_view to_v4 = R"sql(
ALTER TABLE meshes ADD COLUMN codec TEXT NOT NULL DEFAULT 'raw';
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

/// To 5: a bound on the change log. Readers follow the log (Index::follow) a
/// second at a time, so only its recent end is ever read; a trigger keeps the
/// last `change_log_kept` entries and drops older ones as new ones arrive,
/// which bounds the table whoever writes. A reader that falls further behind
/// than that sees a gap in the sequence numbers and reloads instead.
inline constexpr std::string_view to_v5 = R"sql(
CREATE TRIGGER changes_bound AFTER INSERT ON changes BEGIN
  DELETE FROM changes WHERE seq <= new.seq - 100000;
END;
DELETE FROM changes WHERE seq <= (SELECT max(seq) FROM changes) - 100000;
PRAGMA user_version = 5;
)sql";
/// Entries the change log keeps (the constant in to_v5).
inline constexpr long long change_log_kept = 100000;

inline constexpr std::array<Migration, 4> migrations{{{2, to_v2}, {3, to_v3}, {4, to_v4}, {5, to_v5}}};
/// The version a new database gets and older ones are migrated to.
inline constexpr int current_version = migrations.back().version;

/// The SQL that makes an empty database of `version` (1 .. current_version).
inline std::string sql_up_to(int version) {
  std::string sql(v1);
  for (const Migration& m : migrations)
    if (m.version <= version) sql += m.sql;
  return sql;
}

}  // namespace topomatch::storage::schema

// Internal: the Store's connection and prepared statements, shared by
// store.cpp (models and descriptors), migrate.cpp (the schema) and
// collection_options.cpp.
#pragma once

#include "topomatch/storage/store.hpp"

#include "sqlite_handle.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/storage/blob.hpp"

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace topomatch::storage {

using detail::execute;
using detail::sqlite_error;
using detail::Statement;
using detail::StatementUse;
using detail::Transaction;

struct Store::Impl {
  sqlite3* db = nullptr;
  std::filesystem::path path;
  StoreOptions options;
  std::mutex mutex;
  std::filesystem::path reserve;  ///< the reserve file; empty: none (":memory:", read-only, reserve_bytes 0)

  Statement update_report, find_sha, insert_model, insert_descriptor, insert_mesh, select_model, list_all, list_label,
      count_all, count_label, count_named, select_labels, delete_model, select_mesh, model_exists, select_descriptor,
      descriptor_infos, delete_descriptors, insert_ranking, select_ids, scan, scan_one, select_changes, last_change,
      data_version;

  ~Impl() { sqlite3_close_v2(db); }

  Expected<void> prepare_all() {
    struct Item {
      Statement* stmt;
      std::string_view sql;
    };
    const Item items[] = {
        {&find_sha, "SELECT id FROM models WHERE sha256 = ?1"},
        {&update_report, "UPDATE models SET format = ?2, vertices = ?3, faces = ?4, report = ?5 WHERE id = ?1"},
        {&insert_model,
         "INSERT INTO models(name, label, metadata, format, sha256, vertices, faces, report) "
         "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"},
        {&insert_descriptor,
         "INSERT OR REPLACE INTO descriptors(model_id, method, format_version, blob) VALUES(?1, ?2, ?3, ?4)"},
        {&insert_mesh, "INSERT OR REPLACE INTO meshes(model_id, bytes, codec) VALUES(?1, ?2, ?3)"},
        {&select_model,
         "SELECT id, name, label, format, sha256, vertices, faces, created, "
         "EXISTS(SELECT 1 FROM meshes WHERE model_id = models.id), metadata, report FROM models WHERE id = ?1"},
        {&list_all,
         "SELECT id, name, label, format, sha256, vertices, faces, created, "
         "EXISTS(SELECT 1 FROM meshes WHERE model_id = models.id) FROM models "
         "WHERE id > ?4 AND (?5 IS NULL OR instr(lower(name), lower(?5)) > 0) ORDER BY id LIMIT ?1 OFFSET ?2"},
        {&list_label,
         "SELECT id, name, label, format, sha256, vertices, faces, created, "
         "EXISTS(SELECT 1 FROM meshes WHERE model_id = models.id) FROM models WHERE label = ?3 AND id > ?4 "
         "AND (?5 IS NULL OR instr(lower(name), lower(?5)) > 0) ORDER BY id LIMIT ?1 OFFSET ?2"},
        {&count_all, "SELECT count(*) FROM models"},
        {&count_label,
         "SELECT count(*) FROM models WHERE label = ?1 AND (?2 IS NULL OR instr(lower(name), lower(?2)) > 0)"},
        {&count_named, "SELECT count(*) FROM models WHERE instr(lower(name), lower(?1)) > 0"},
        {&select_labels, "SELECT label, count(*) FROM models GROUP BY label ORDER BY label IS NULL, label"},
        {&delete_model, "DELETE FROM models WHERE id = ?1"},
        {&select_mesh, "SELECT bytes, codec FROM meshes WHERE model_id = ?1"},
        {&model_exists, "SELECT 1 FROM models WHERE id = ?1"},
        {&select_descriptor, "SELECT blob FROM descriptors WHERE model_id = ?1 AND method = ?2"},
        {&descriptor_infos,
         "SELECT method, format_version, length(blob) FROM descriptors WHERE model_id = ?1 ORDER BY method"},
        {&delete_descriptors, "DELETE FROM descriptors WHERE model_id = ?1"},
        {&insert_ranking,
         "INSERT OR REPLACE INTO ranking(model_id, format_version, signature, d2, spectral, shapedna) "
         "VALUES(?1, ?2, ?3, ?4, ?5, ?6)"},
        {&select_ids, "SELECT id FROM models ORDER BY id"},
        {&scan,
         "SELECT m.id, m.name, m.label, r.signature, r.d2, r.spectral, r.shapedna FROM models AS m "
         "LEFT JOIN ranking AS r ON r.model_id = m.id ORDER BY m.id"},
        {&scan_one,
         "SELECT m.id, m.name, m.label, r.signature, r.d2, r.spectral, r.shapedna FROM models AS m "
         "LEFT JOIN ranking AS r ON r.model_id = m.id WHERE m.id = ?1"},
        {&select_changes, "SELECT seq, model_id, op FROM changes WHERE seq > ?1 ORDER BY seq LIMIT ?2"},
        // The last number handed out, even when its entry is gone (AUTOINCREMENT
        // never reuses one): what a follower starts after.
        {&last_change, "SELECT coalesce((SELECT seq FROM sqlite_sequence WHERE name = 'changes'), 0)"},
        {&data_version, "PRAGMA data_version"},
    };
    for (const Item& item : items) {
      auto s = Statement::prepare(db, item.sql);
      if (!s) return std::unexpected(s.error());
      *item.stmt = std::move(*s);
    }
    return {};
  }

  Expected<int> user_version() {
    auto s = Statement::prepare(db, "PRAGMA user_version");
    if (!s) return std::unexpected(s.error());
    StatementUse use(*s);
    if (use.step() != SQLITE_ROW) return sqlite_error(db, "user_version");
    return static_cast<int>(use.int64(0));
  }

  Expected<bool> exists(ModelId id) {
    StatementUse use(model_exists);
    use.bind(1, id);
    const int rc = use.step();
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    return sqlite_error(db, "model lookup");
  }

  /// A read transaction in which model `id` exists (not_found otherwise), so
  /// that the reads which follow see that model whole or not at all.
  Expected<Transaction> begin_read_of(ModelId id) {
    auto tx = Transaction::begin(db, false);
    if (!tx) return std::unexpected(tx.error());
    auto found = exists(id);
    if (!found) return std::unexpected(found.error());
    if (!*found) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id));
    return tx;
  }

  Expected<void> write_descriptor(ModelId id, std::string_view method, std::uint32_t version, std::string_view blob) {
    StatementUse use(insert_descriptor);
    use.bind(1, id);
    use.bind(2, method);
    use.bind(3, static_cast<std::int64_t>(version));
    use.bind_blob(4, blob);
    if (use.step() != SQLITE_DONE) return sqlite_error(db, "insert descriptor");
    return {};
  }

  /// The snapshot's row: the paper method's signature (derived from `topo`)
  /// and the blobs of the other methods' ranking forms.
  struct RankingRow {
    std::uint32_t version = 0;
    std::string signature;
    std::optional<std::string> d2, spectral, shapedna;
  };
  Expected<void> write_ranking(ModelId id, const RankingRow& row) {
    StatementUse use(insert_ranking);
    use.bind(1, id);
    use.bind(2, static_cast<std::int64_t>(row.version));
    use.bind_blob(3, row.signature);
    if (row.d2) use.bind_blob(4, *row.d2);
    if (row.spectral) use.bind_blob(5, *row.spectral);
    if (row.shapedna) use.bind_blob(6, *row.shapedna);
    if (use.step() != SQLITE_DONE) return sqlite_error(db, "insert ranking row");
    return {};
  }

  /// Writes one descriptor row after checking that its blob reads back: a
  /// NaN from extraction or a point with the wrong band count is refused at
  /// write instead of stored as a corrupt record.
  template <class T, class Decode>
  Expected<std::string> checked_write(ModelId id, Method method, const T& value, const std::string& blob, Decode decode) {
    if (auto back = decode(blob); !back) {
      return make_error(ErrorCode::descriptor_failed,
                        std::string(descriptor_key(method)) + " descriptor is invalid: " + back.error().message);
    }
    if (auto ok = write_descriptor(id, descriptor_key(method), value.format_version, blob); !ok)
      return std::unexpected(ok.error());
    return blob;
  }

  /// Store::put's work inside a write transaction the caller holds.
  Expected<PutResult> put_locked(const NewModel& model);

  Expected<void> write_descriptors(ModelId id, const NewModel& m) {
    RankingRow row;
    row.version = m.topo.format_version;
    const auto topo = checked_write(id, Method::paper, m.topo, encode_descriptor(m.topo),
                                    [](const std::string& b) { return decode_descriptor(b); });
    if (!topo) return std::unexpected(topo.error());
    row.signature = encode_signature(signature(m.topo));
    if (m.d2) {
      auto blob = checked_write(id, Method::d2, *m.d2, encode_d2(*m.d2), [](const std::string& b) { return decode_d2(b); });
      if (!blob) return std::unexpected(blob.error());
      row.d2 = std::move(*blob);
    }
    if (m.spectral) {
      if (m.spectral->point_hks.size() != m.topo.points.size())
        return make_error(ErrorCode::descriptor_failed, "spectral descriptor has a signature for another point count");
      auto blob = checked_write(id, Method::spectral, *m.spectral, encode_spectral(*m.spectral),
                                [](const std::string& b) { return decode_spectral(b); });
      if (!blob) return std::unexpected(blob.error());
      row.spectral = encode_spectral_signature(spectral_signature(*m.spectral, m.topo));
    }
    if (m.shapedna) {
      auto blob = checked_write(id, Method::shapedna, *m.shapedna, encode_shapedna(*m.shapedna),
                                [](const std::string& b) { return decode_shapedna(b); });
      if (!blob) return std::unexpected(blob.error());
      row.shapedna = std::move(*blob);
    }
    return write_ranking(id, row);
  }

  /// The blob of one descriptor row; nullopt when the row is missing.
  Expected<std::optional<std::string>> descriptor_blob(ModelId id, std::string_view method) {
    StatementUse use(select_descriptor);
    use.bind(1, id);
    use.bind(2, method);
    const int rc = use.step();
    if (rc == SQLITE_ROW) return std::string(use.blob(0));
    if (rc != SQLITE_DONE) return sqlite_error(db, "select descriptor");
    return std::nullopt;
  }

  /// Creates the schema in a new database or applies the migrations an
  /// older one lacks, in one write transaction (migrate.cpp).
  Expected<void> create_or_migrate();
  /// A version 1 file has no `ranking` rows: they are derived from its topo
  /// and d2 blobs once the schema is current (migrate.cpp).
  Expected<void> derive_ranking_of_v1();
};

}  // namespace topomatch::storage

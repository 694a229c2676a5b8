// The SQLite model index of store.hpp. Schema text: schema.hpp.
// Durability: WAL with synchronous=FULL, so a put() that returned has reached
// the disk; a process killed at any moment leaves either the whole model or
// nothing (SQLite's atomic commit), which the crash test of
// tests/server/ingest_cli_test.cpp checks by killing `topomatch ingest`.
#include "topomatch/storage/store.hpp"

#include <zstd.h>

#include "sqlite_handle.hpp"
#include "topomatch/model/analysis.hpp"
#include "topomatch/base/sha256.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/storage/blob.hpp"
#include "topomatch/storage/schema.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <mutex>

namespace topomatch::storage {

using detail::execute;
using detail::sqlite_error;
using detail::Statement;
using detail::StatementUse;
using detail::Transaction;

namespace {

/// Stored mesh bytes are zstd frames at level 3: 2.4-2.6x smaller on the
/// shared sets' 5k-vertex OFF files (docs/scaling.md).
std::string compressed(std::string_view bytes) {
  std::string out(ZSTD_compressBound(bytes.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), 3);
  if (ZSTD_isError(n)) return {};  // cannot happen with a bound-sized buffer
  out.resize(n);
  return out;
}

/// The IndexRow of the scan statements' current row (id, name, label and
/// the four ranking blobs, in that order); views into the statement.
IndexRow index_row_of(StatementUse& use) {
  IndexRow r;
  r.id = use.int64(0);
  r.name = use.text(1);
  if (!use.is_null(2)) r.label = use.text(2);
  r.signature_blob = use.blob(3);
  if (!use.is_null(4)) r.d2_blob = use.blob(4);
  if (!use.is_null(5)) r.spectral_blob = use.blob(5);
  if (!use.is_null(6)) r.shapedna_blob = use.blob(6);
  return r;
}

/// nullopt for anything that is not one whole zstd frame of known size.
std::optional<std::string> decompressed(std::string_view frame) {
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN || size > (std::uint64_t{1} << 32))
    return std::nullopt;
  std::string out(static_cast<std::size_t>(size), '\0');
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(n) || n != out.size()) return std::nullopt;
  return out;
}


std::optional<MeshFormat> format_from_column(std::string_view text) noexcept { return mesh_format_from_name(text); }

/// Makes `path` a file of `bytes` allocated bytes, if it is not one already;
/// best effort: without room, no (or a partial, removed) file.
void ensure_reserve(const std::filesystem::path& path, std::uint64_t bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && static_cast<std::uint64_t>(st.st_blocks) * 512 >= bytes) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return;
  const bool made = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes)) == 0;
  ::close(fd);
  if (!made) ::unlink(path.c_str());
}

}  // namespace

std::string_view descriptor_key(Method method) noexcept {
  switch (method) {
    case Method::paper: return "topo";
    case Method::d2: return "d2";
    case Method::spectral: return "spectral";
    case Method::shapedna: return "shapedna";
  }
  return "topo";
}

NewModel new_model(std::string name, std::string mesh_bytes, const Analysis& analysis,
                   std::optional<std::string> label, std::string metadata) {
  NewModel m;
  m.name = std::move(name);
  m.label = std::move(label);
  m.metadata = std::move(metadata);
  m.sha256 = sha256_hex(std::as_bytes(std::span(mesh_bytes.data(), mesh_bytes.size())));
  m.mesh_bytes = std::move(mesh_bytes);
  m.report = analysis.report;
  m.topo = analysis.topo;
  m.d2 = analysis.d2;
  m.spectral = analysis.spectral;
  m.shapedna = analysis.shapedna;
  return m;
}

struct Store::Impl {
  sqlite3* db = nullptr;
  std::filesystem::path path;
  StoreOptions options;
  std::mutex mutex;
  std::filesystem::path reserve;  ///< the reserve file; empty: none (":memory:", read-only, reserve_bytes 0)

  Statement find_sha, insert_model, insert_descriptor, insert_mesh, select_model, list_all, list_label,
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

  Expected<void> create_or_migrate();
  /// v1, v2 or v3 to v4 inside the caller's transaction.
  Expected<void> migrate_to_v4(int version);
};

namespace {

ModelSummary summary_from(const StatementUse& use) {
  ModelSummary s;
  s.id = use.int64(0);
  s.name = std::string(use.text(1));
  if (!use.is_null(2)) s.label = std::string(use.text(2));
  s.format = format_from_column(use.text(3)).value_or(MeshFormat::off);
  s.sha256 = std::string(use.text(4));
  s.vertices = static_cast<std::uint64_t>(use.int64(5));
  s.faces = static_cast<std::uint64_t>(use.int64(6));
  s.created = std::string(use.text(7));
  s.has_mesh = use.int64(8) != 0;
  return s;
}

}  // namespace

Expected<void> Store::Impl::create_or_migrate() {
  auto version = user_version();
  if (!version) return std::unexpected(version.error());
  if (*version == schema_version) return {};
  if (*version > schema_version) {
    return make_error(ErrorCode::database_error, "database schema version " + std::to_string(*version) +
                                                     " is newer than this build's " + std::to_string(schema_version));
  }
  if (options.read_only) {
    return make_error(ErrorCode::database_error, "database schema version " + std::to_string(*version) +
                                                     " needs a migration; open it once read-write");
  }
  auto tx = Transaction::begin(db, true);
  if (!tx) return std::unexpected(tx.error());
  // Another process may have migrated between the check and the lock.
  version = user_version();
  if (!version) return std::unexpected(version.error());
  if (*version == schema_version) return tx->commit();
  if (*version == 0) {
    for (const auto sql : {schema::v3, schema::v4_meshes_codec, schema::v4_additions, schema::v5_change_log_bound})
      if (auto ok = execute(db, std::string(sql).c_str()); !ok) return ok;
    return tx->commit();
  }
  if (*version < 5) {
    if (*version < 4)
      if (auto ok = migrate_to_v4(*version); !ok) return ok;
    if (auto ok = execute(db, std::string(schema::v5_change_log_bound).c_str()); !ok) return ok;
    return tx->commit();
  }
  return make_error(ErrorCode::database_error, "unknown database schema version " + std::to_string(*version));
}

Expected<void> Store::Impl::migrate_to_v4(int version) {
  const auto v3_to_v4 = [this]() -> Expected<void> {
    for (const auto sql : {schema::v4_meshes_codec, schema::v4_additions})
      if (auto ok = execute(db, std::string(sql).c_str()); !ok) return ok;
    return {};
  };
  if (version == 1) {
    if (auto ok = execute(db, std::string(schema::migrate_v1_to_v2).c_str()); !ok) return ok;
    // v2 ranks from the `ranking` table: derive it for every v1 model. A v1
    // topo blob that fails validation gets no ranking row: that model is
    // reported as corrupt when read, rather than failing the whole migration.
    auto rows = Statement::prepare(db,
                                   "SELECT t.model_id, t.format_version, t.blob, d.blob FROM descriptors AS t "
                                   "LEFT JOIN descriptors AS d ON d.model_id = t.model_id AND d.method = 'd2' "
                                   "WHERE t.method = 'topo'");
    if (!rows) return std::unexpected(rows.error());
    struct Pending {
      ModelId id;
      std::uint32_t version;
      std::string signature;
      std::optional<std::string> d2;
    };
    std::vector<Pending> pending;
    {
      StatementUse use(*rows);
      int rc;
      while ((rc = use.step()) == SQLITE_ROW) {
        auto topo = decode_descriptor(use.blob(2));
        if (!topo) continue;
        std::optional<std::string> d2;
        if (!use.is_null(3)) d2 = std::string(use.blob(3));
        pending.push_back({use.int64(0), static_cast<std::uint32_t>(use.int64(1)), encode_signature(signature(*topo)),
                           std::move(d2)});
      }
      if (rc != SQLITE_DONE) return sqlite_error(db, "migrate v1");
    }
    if (auto ok = execute(db, std::string(schema::migrate_v2_to_v3).c_str()); !ok) return ok;
    if (auto ok = v3_to_v4(); !ok) return ok;
    if (auto ok = prepare_all(); !ok) return ok;
    for (Pending& p : pending) {
      RankingRow row{p.version, std::move(p.signature), std::move(p.d2), std::nullopt, std::nullopt};
      if (auto ok = write_ranking(p.id, row); !ok) return ok;
    }
    return {};
  }
  if (version == 2)
    if (auto ok = execute(db, std::string(schema::migrate_v2_to_v3).c_str()); !ok) return ok;
  if (version == 2 || version == 3) return v3_to_v4();
  return make_error(ErrorCode::database_error, "unknown database schema version " + std::to_string(version));
}

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

Expected<Store> Store::open(const std::filesystem::path& path, const StoreOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  const bool memory = path == ":memory:";
  impl->path = memory ? std::filesystem::path() : path;
  int flags = SQLITE_OPEN_NOMUTEX;  // Impl::mutex serializes use of the connection.
  flags |= options.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!options.read_only && (options.create || memory)) flags |= SQLITE_OPEN_CREATE;
  const std::string name = memory ? std::string(":memory:") : path.string();
  if (sqlite3_open_v2(name.c_str(), &impl->db, flags, nullptr) != SQLITE_OK) {
    return sqlite_error(impl->db, "open " + name);
  }
  sqlite3_extended_result_codes(impl->db, 1);
  sqlite3_busy_timeout(impl->db, static_cast<int>(options.busy_timeout.count()));
  if (!options.read_only && !memory) {
    // page_size only takes effect on a new, empty file (schema.hpp says why 16 KiB).
    for (const char* pragma : {"PRAGMA page_size = 16384", "PRAGMA journal_mode = WAL"}) {
      if (auto ok = execute(impl->db, pragma); !ok) return std::unexpected(ok.error());
    }
  }
  for (const char* pragma : {"PRAGMA foreign_keys = ON", "PRAGMA synchronous = FULL", "PRAGMA recursive_triggers = ON"}) {
    if (auto ok = execute(impl->db, pragma); !ok) return std::unexpected(ok.error());
  }
  if (auto ok = impl->create_or_migrate(); !ok) return std::unexpected(ok.error());
  if (auto ok = impl->prepare_all(); !ok) return std::unexpected(ok.error());
  if (!options.read_only && !memory && options.reserve_bytes > 0) {
    impl->reserve = path.string() + "-reserve";
    ensure_reserve(impl->reserve, options.reserve_bytes);
  }
  return Store(std::move(impl));
}

Expected<PutResult> Store::Impl::put_locked(const NewModel& model) {
  assert(model.sha256 == sha256_hex(std::as_bytes(std::span(model.mesh_bytes.data(), model.mesh_bytes.size()))));
  {
    StatementUse use(find_sha);
    use.bind(1, std::string_view(model.sha256));
    const int rc = use.step();
    if (rc == SQLITE_ROW) return PutResult{use.int64(0), true};
    if (rc != SQLITE_DONE) return sqlite_error(db, "find by sha256");
  }
  ModelId id = 0;
  {
    StatementUse use(insert_model);
    use.bind(1, std::string_view(model.name));
    use.bind(2, model.label);
    use.bind(3, std::string_view(model.metadata));
    use.bind(4, to_string(model.report.format));
    use.bind(5, std::string_view(model.sha256));
    use.bind(6, static_cast<std::int64_t>(model.report.vertices));
    use.bind(7, static_cast<std::int64_t>(model.report.faces));
    use.bind_blob(8, encode_mesh_report(model.report));
    if (use.step() != SQLITE_DONE) return sqlite_error(db, "insert model");
    id = sqlite3_last_insert_rowid(db);
  }
  if (auto ok = write_descriptors(id, model); !ok) return std::unexpected(ok.error());
  if (options.keep_mesh) {
    const std::string packed = compressed(model.mesh_bytes);
    StatementUse use(insert_mesh);
    use.bind(1, id);
    use.bind_blob(2, packed);
    use.bind(3, std::string_view("zstd"));
    if (use.step() != SQLITE_DONE) return sqlite_error(db, "insert mesh bytes");
  }
  return PutResult{id, false};
}

Expected<PutResult> Store::put(const NewModel& model) {
  std::lock_guard lock(impl_->mutex);
  auto tx = Transaction::begin(impl_->db, true);
  if (!tx) return std::unexpected(tx.error());
  auto put = impl_->put_locked(model);
  if (!put) return put;
  if (auto ok = tx->commit(); !ok) return std::unexpected(ok.error());
  return put;
}

Expected<std::vector<PutResult>> Store::put_all(std::span<const NewModel> models) {
  std::lock_guard lock(impl_->mutex);
  auto tx = Transaction::begin(impl_->db, true);
  if (!tx) return std::unexpected(tx.error());
  std::vector<PutResult> out;
  out.reserve(models.size());
  for (const NewModel& model : models) {
    auto put = impl_->put_locked(model);
    if (!put) return std::unexpected(put.error());
    out.push_back(*put);
  }
  if (auto ok = tx->commit(); !ok) return std::unexpected(ok.error());
  return out;
}

Expected<ModelRecord> Store::get(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->select_model);
  use.bind(1, id);
  const int rc = use.step();
  if (rc == SQLITE_DONE) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id));
  if (rc != SQLITE_ROW) return sqlite_error(impl_->db, "select model");
  ModelRecord r;
  static_cast<ModelSummary&>(r) = summary_from(use);
  r.metadata = std::string(use.text(9));
  auto report = decode_mesh_report(use.blob(10));
  if (!report) {
    return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": " + report.error().message);
  }
  r.report = std::move(*report);
  return r;
}

Expected<std::optional<ModelId>> Store::find_by_sha256(std::string_view sha256_hex) {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->find_sha);
  use.bind(1, sha256_hex);
  const int rc = use.step();
  if (rc == SQLITE_ROW) return std::optional<ModelId>(use.int64(0));
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "find by sha256");
  return std::optional<ModelId>();
}

Expected<ModelPage> Store::list(const ModelQuery& query) {
  if (query.limit < 1 || query.limit > ModelQuery::max_page_size) {
    return make_error(ErrorCode::bad_parameter,
                      "limit must be in 1.." + std::to_string(ModelQuery::max_page_size));
  }
  if (query.offset > static_cast<std::uint64_t>(INT64_MAX)) {
    return make_error(ErrorCode::bad_parameter, "offset out of range");
  }
  std::lock_guard lock(impl_->mutex);
  Impl& s = *impl_;
  // One read transaction so that the page and the total agree.
  auto tx = Transaction::begin(s.db, false);
  if (!tx) return std::unexpected(tx.error());
  ModelPage page;
  {
    StatementUse use(query.label ? s.list_label : s.list_all);
    use.bind(1, static_cast<std::int64_t>(query.limit));
    use.bind(2, static_cast<std::int64_t>(query.offset));
    if (query.label) use.bind(3, std::string_view(*query.label));
    use.bind(4, query.after);
    use.bind(5, query.name);
    int rc;
    while ((rc = use.step()) == SQLITE_ROW) page.models.push_back(summary_from(use));
    if (rc != SQLITE_DONE) return sqlite_error(s.db, "list models");
  }
  {
    StatementUse use(query.label ? s.count_label : query.name ? s.count_named : s.count_all);
    if (query.label) {
      use.bind(1, std::string_view(*query.label));
      use.bind(2, query.name);
    } else if (query.name) {
      use.bind(1, std::string_view(*query.name));
    }
    if (use.step() != SQLITE_ROW) return sqlite_error(s.db, "count models");
    page.total = static_cast<std::uint64_t>(use.int64(0));
  }
  if (auto ok = tx->commit(); !ok) return std::unexpected(ok.error());
  return page;
}

Expected<std::vector<LabelCount>> Store::labels() {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->select_labels);
  std::vector<LabelCount> labels;
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) {
    LabelCount row;
    if (!use.is_null(0)) row.label = std::string(use.text(0));
    row.models = static_cast<std::uint64_t>(use.int64(1));
    labels.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "list labels");
  return labels;
}

Expected<void> Store::remove(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  Impl& s = *impl_;
  const auto delete_once = [&]() -> Expected<void> {
    StatementUse use(s.delete_model);
    use.bind(1, id);
    if (use.step() != SQLITE_DONE) return sqlite_error(s.db, "delete model");
    if (sqlite3_changes(s.db) == 0) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id));
    return {};
  };
  auto removed = delete_once();
  // A full disk must not block the way out: an operator frees space by
  // deleting. The reserve's blocks go back to the file system for the
  // journal of this delete, and the delete runs again.
  if (!removed && removed.error().code == ErrorCode::disk_full && !s.reserve.empty() &&
      ::unlink(s.reserve.c_str()) == 0) {
    removed = delete_once();
  }
  if (removed && !s.reserve.empty()) ensure_reserve(s.reserve, s.options.reserve_bytes);
  return removed;
}

Expected<std::uint64_t> Store::count() {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->count_all);
  if (use.step() != SQLITE_ROW) return sqlite_error(impl_->db, "count models");
  return static_cast<std::uint64_t>(use.int64(0));
}

Expected<std::optional<std::string>> Store::mesh_bytes(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  auto tx = impl_->begin_read_of(id);
  if (!tx) return std::unexpected(tx.error());
  StatementUse use(impl_->select_mesh);
  use.bind(1, id);
  const int rc = use.step();
  if (rc == SQLITE_ROW) {
    if (use.text(1) == "raw") return std::optional<std::string>(std::string(use.blob(0)));
    auto bytes = use.text(1) == "zstd" ? decompressed(use.blob(0)) : std::nullopt;
    if (!bytes)
      return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": the stored mesh bytes do not decode");
    return std::optional<std::string>(std::move(*bytes));
  }
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "select mesh bytes");
  return std::optional<std::string>();
}

Expected<Descriptor> Store::descriptor(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  auto blob = impl_->descriptor_blob(id, "topo");
  if (!blob) return std::unexpected(blob.error());
  if (!*blob) return make_error(ErrorCode::not_found, "no topo descriptor for model " + std::to_string(id));
  auto d = decode_descriptor(std::string_view(**blob));
  if (!d) return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": " + d.error().message);
  return d;
}

Expected<std::vector<DescriptorInfo>> Store::descriptors(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  auto tx = impl_->begin_read_of(id);
  if (!tx) return std::unexpected(tx.error());
  StatementUse use(impl_->descriptor_infos);
  use.bind(1, id);
  std::vector<DescriptorInfo> out;
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) {
    out.push_back({std::string(use.text(0)), static_cast<std::uint32_t>(use.int64(1)),
                   static_cast<std::uint64_t>(use.int64(2))});
  }
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "list descriptors");
  return out;
}

Expected<SpectralDescriptor> Store::spectral(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  auto blob = impl_->descriptor_blob(id, descriptor_key(Method::spectral));
  if (!blob) return std::unexpected(blob.error());
  if (!*blob) return make_error(ErrorCode::not_found, "no spectral descriptor for model " + std::to_string(id));
  auto d = decode_spectral(std::string_view(**blob));
  if (!d) return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": " + d.error().message);
  return d;
}

Expected<void> Store::validate(ModelId id) {
  std::lock_guard lock(impl_->mutex);
  Impl& s = *impl_;
  auto tx = s.begin_read_of(id);
  if (!tx) return std::unexpected(tx.error());
  const auto corrupt = [&](std::string_view what, const Error& e) {
    return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": " + std::string(what) + ": " + e.message);
  };
  auto topo_blob = s.descriptor_blob(id, descriptor_key(Method::paper));
  if (!topo_blob) return std::unexpected(topo_blob.error());
  if (!*topo_blob) return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + " has no topo descriptor");
  auto topo = decode_descriptor(**topo_blob);
  if (!topo) return corrupt("topo descriptor", topo.error());
  std::optional<SpectralDescriptor> spectral;
  for (const Method m : {Method::d2, Method::spectral, Method::shapedna}) {
    auto blob = s.descriptor_blob(id, descriptor_key(m));
    if (!blob) return std::unexpected(blob.error());
    if (!*blob) continue;
    Expected<void> ok;
    if (m == Method::d2) {
      if (auto d = decode_d2(**blob); !d) ok = std::unexpected(d.error());
    } else if (m == Method::spectral) {
      if (auto d = decode_spectral(**blob); !d) ok = std::unexpected(d.error());
      else spectral = std::move(*d);
    } else if (auto d = decode_shapedna(**blob); !d) {
      ok = std::unexpected(d.error());
    }
    if (!ok) return corrupt(std::string(descriptor_key(m)) + " descriptor", ok.error());
  }
  auto row = Statement::prepare(s.db, "SELECT signature, d2, spectral, shapedna FROM ranking WHERE model_id = ?1");
  if (!row) return std::unexpected(row.error());
  StatementUse use(*row);
  use.bind(1, id);
  const int rc = use.step();
  if (rc == SQLITE_DONE) return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + " has no ranking row");
  if (rc != SQLITE_ROW) return sqlite_error(s.db, "select ranking row");
  auto sig = decode_signature(use.blob(0));
  if (!sig) return corrupt("ranking signature", sig.error());
  if (encode_signature(*sig) != encode_signature(signature(*topo)))
    return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": the ranking signature is not the descriptor's");
  if (!use.is_null(1))
    if (auto d = decode_d2(use.blob(1)); !d) return corrupt("ranking d2", d.error());
  if (!use.is_null(2)) {
    auto ss = decode_spectral_signature(use.blob(2));
    if (!ss) return corrupt("ranking spectral signature", ss.error());
    if (!spectral || encode_spectral_signature(*ss) != encode_spectral_signature(spectral_signature(*spectral, *topo)))
      return make_error(ErrorCode::corrupt_record,
                        "model " + std::to_string(id) + ": the ranking spectral signature is not the descriptor's");
  } else if (spectral) {
    return make_error(ErrorCode::corrupt_record, "model " + std::to_string(id) + ": no ranking spectral signature");
  }
  if (!use.is_null(3))
    if (auto d = decode_shapedna(use.blob(3)); !d) return corrupt("ranking shapedna", d.error());
  return {};
}

Expected<void> Store::replace_descriptors(ModelId id, const NewModel& model) {
  std::lock_guard lock(impl_->mutex);
  Impl& s = *impl_;
  auto tx = Transaction::begin(s.db, true);
  if (!tx) return std::unexpected(tx.error());
  auto exists = s.exists(id);
  if (!exists) return std::unexpected(exists.error());
  if (!*exists) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id));
  {
    StatementUse use(s.delete_descriptors);
    use.bind(1, id);
    if (use.step() != SQLITE_DONE) return sqlite_error(s.db, "delete descriptors");
  }
  if (auto ok = s.write_descriptors(id, model); !ok) return ok;
  return tx->commit();
}

Expected<std::optional<CollectionOptions>> Store::collection_options() {
  std::lock_guard lock(impl_->mutex);
  // Only the heads, counted by the schema's triggers: a large collection's
  // blobs are never read here.
  static_assert(descriptor_options_head_bytes == 38 && spectral_options_head_bytes == 28,
                "the descriptor_heads triggers (schema.hpp) cut heads of these lengths");
  auto s = Statement::prepare(impl_->db,
                              "SELECT head, models, first_model, format_version FROM descriptor_heads "
                              "WHERE method = 'topo'");
  if (!s) return std::unexpected(s.error());
  struct Group {
    DescriptorOptions options;
    std::uint64_t models = 0;
    ModelId first = 0;
  };
  std::vector<Group> groups;
  std::uint64_t outdated = 0;
  StatementUse use(*s);
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) {
    // An unreadable head is a corrupt model, reported when it is read.
    auto options = decode_descriptor_options(use.blob(0));
    if (!options) continue;
    const auto models = static_cast<std::uint64_t>(use.int64(1));
    const ModelId first = use.int64(2);
    if (use.int64(3) < static_cast<std::int64_t>(Descriptor::current_format_version)) outdated += models;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.options == *options; });
    if (it == groups.end()) {
      groups.push_back({*options, models, first});
    } else {
      it->models += models;
      it->first = std::min(it->first, first);
    }
  }
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "collection options");
  if (groups.empty()) return std::optional<CollectionOptions>();
  const auto best = std::min_element(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
    return a.models != b.models ? a.models > b.models : a.first < b.first;
  });
  CollectionOptions out;
  out.options = best->options;
  out.models = best->models;
  for (const Group& g : groups) out.others += g.models;
  out.others -= best->models;
  out.outdated = outdated;

  // The spectral descriptors the same way, and what lacks one.
  auto spectral = Statement::prepare(impl_->db,
                                     "SELECT head, models, first_model, format_version FROM descriptor_heads "
                                     "WHERE method = 'spectral'");
  if (!spectral) return std::unexpected(spectral.error());
  struct SpectralGroup {
    SpectralOptions options;
    std::uint64_t models = 0;
    ModelId first = 0;
  };
  std::vector<SpectralGroup> spectral_groups;
  std::uint64_t with_spectral = 0;
  {
    StatementUse sg(*spectral);
    while ((rc = sg.step()) == SQLITE_ROW) {
      const auto models = static_cast<std::uint64_t>(sg.int64(1));
      with_spectral += models;
      auto options = decode_spectral_options(sg.blob(0));
      if (!options) continue;
      if (sg.int64(3) < static_cast<std::int64_t>(SpectralDescriptor::current_format_version)) out.spectral_outdated += models;
      auto it = std::find_if(spectral_groups.begin(), spectral_groups.end(),
                             [&](const SpectralGroup& g) { return g.options == *options; });
      if (it == spectral_groups.end()) {
        spectral_groups.push_back({*options, models, sg.int64(2)});
      } else {
        it->models += models;
        it->first = std::min(it->first, sg.int64(2));
      }
    }
    if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "collection spectral options");
  }
  if (!spectral_groups.empty()) {
    const auto most = std::min_element(spectral_groups.begin(), spectral_groups.end(),
                                       [](const SpectralGroup& a, const SpectralGroup& b) {
                                         return a.models != b.models ? a.models > b.models : a.first < b.first;
                                       });
    out.spectral = most->options;
    for (const SpectralGroup& g : spectral_groups)
      if (&g != &*most) out.spectral_others += g.models;
  }
  auto counts = Statement::prepare(impl_->db,
                                   "SELECT (SELECT count(*) FROM models), "
                                   "(SELECT count(*) FROM descriptors WHERE method = 'shapedna')");
  if (!counts) return std::unexpected(counts.error());
  StatementUse cu(*counts);
  if (cu.step() != SQLITE_ROW) return sqlite_error(impl_->db, "collection counts");
  const auto models = static_cast<std::uint64_t>(cu.int64(0));
  out.spectral_missing = models > with_spectral ? models - with_spectral : 0;
  const auto with_shapedna = static_cast<std::uint64_t>(cu.int64(1));
  out.shapedna_missing = models > with_shapedna ? models - with_shapedna : 0;
  return std::optional<CollectionOptions>(out);
}

Expected<std::vector<ModelId>> Store::ids() {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->select_ids);
  std::vector<ModelId> out;
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) out.push_back(use.int64(0));
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "list ids");
  return out;
}

Expected<std::uint64_t> Store::scan_index(const std::function<void(const IndexRow&)>& row) {
  std::lock_guard lock(impl_->mutex);
  auto tx = Transaction::begin(impl_->db, false);
  if (!tx) return std::unexpected(tx.error());
  StatementUse use(impl_->scan);
  std::uint64_t n = 0;
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) {
    row(index_row_of(use));
    ++n;
  }
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "scan index");
  if (auto ok = tx->commit(); !ok) return std::unexpected(ok.error());
  return n;
}

Expected<std::vector<Change>> Store::changes_since(std::int64_t seq, std::size_t limit) {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->select_changes);
  use.bind(1, seq);
  use.bind(2, static_cast<std::int64_t>(limit));
  std::vector<Change> out;
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) out.push_back({use.int64(0), use.int64(1), use.text(2) == "remove"});
  if (rc != SQLITE_DONE) return sqlite_error(impl_->db, "read the change log");
  return out;
}

Expected<std::int64_t> Store::last_change() {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->last_change);
  if (use.step() != SQLITE_ROW) return sqlite_error(impl_->db, "read the change log");
  return use.int64(0);
}

Expected<std::int64_t> Store::data_version() {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->data_version);
  if (use.step() != SQLITE_ROW) return sqlite_error(impl_->db, "data_version");
  return use.int64(0);
}

Expected<void> Store::index_row(ModelId id, const std::function<void(const IndexRow&)>& row) {
  std::lock_guard lock(impl_->mutex);
  StatementUse use(impl_->scan_one);
  use.bind(1, id);
  const int rc = use.step();
  if (rc == SQLITE_DONE) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id));
  if (rc != SQLITE_ROW) return sqlite_error(impl_->db, "read index row");
  row(index_row_of(use));
  return {};
}

const std::filesystem::path& Store::path() const noexcept { return impl_->path; }
const StoreOptions& Store::options() const noexcept { return impl_->options; }

}  // namespace topomatch::storage

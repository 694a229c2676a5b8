// The SQLite model index of store.hpp: models, their descriptors and meshes.
// The schema and its migrations: schema.hpp, migrate.cpp.
// Durability: WAL with synchronous=FULL, so a put() that returned has reached
// the disk; a process killed at any moment leaves either the whole model or
// nothing (SQLite's atomic commit), which the crash test of
// tests/server/ingest_cli_test.cpp checks by killing `topomatch ingest`.
#include "store_impl.hpp"

#include "mesh_codec.hpp"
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

using detail::compressed;
using detail::decompressed;

namespace {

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

std::optional<MeshFormat> format_from_column(std::string_view text) noexcept { return mesh_format_from_name(text); }

/// Makes `path` a file of `bytes` allocated bytes, if it is not one already;
/// without room, no (or a partial, removed) file. True when the reserve is
/// there afterwards.
bool ensure_reserve(const std::filesystem::path& path, std::uint64_t bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && static_cast<std::uint64_t>(st.st_blocks) * 512 >= bytes) return true;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) return false;
  const bool made = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes)) == 0;
  ::close(fd);
  if (!made) ::unlink(path.c_str());
  return made;
}

/// A write that would use the room a delete needs is refused while the
/// reserve cannot be made again (after a delete on a full disk gave it
/// back): so the next delete works too.
Expected<void> reserve_kept(const std::filesystem::path& reserve, std::uint64_t bytes) {
  if (reserve.empty() || ensure_reserve(reserve, bytes)) return {};
  return make_error(ErrorCode::disk_full,
                    "the disk has no room for new models: the " + std::to_string(bytes >> 20) +
                        " MiB kept free for deletes cannot be set aside again (delete models or free disk space)");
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

namespace {

ModelSummary summary_from(const StatementUse& use) {
  ModelSummary s;
  s.id = use.int64(0);
  s.name = std::string(use.text(1));
  if (!use.is_null(2)) s.label = std::string(use.text(2));
  s.format = format_from_column(use.text(3)).value_or(MeshFormat::off);
  s.sha256 = std::string(use.text(4));
  // A negative count is a corrupt row (the store writes none): read as 0, not
  // wrapped to 18446744073709551611.
  s.vertices = static_cast<std::uint64_t>(std::max<std::int64_t>(0, use.int64(5)));
  s.faces = static_cast<std::uint64_t>(std::max<std::int64_t>(0, use.int64(6)));
  s.created = std::string(use.text(7));
  s.has_mesh = use.int64(8) != 0;
  return s;
}

}  // namespace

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
  if (auto kept = reserve_kept(impl_->reserve, impl_->options.reserve_bytes); !kept) return std::unexpected(kept.error());
  auto tx = Transaction::begin(impl_->db, true);
  if (!tx) return std::unexpected(tx.error());
  auto put = impl_->put_locked(model);
  if (!put) return put;
  if (auto ok = tx->commit(); !ok) return std::unexpected(ok.error());
  return put;
}

Expected<std::vector<PutResult>> Store::put_all(std::span<const NewModel> models) {
  std::lock_guard lock(impl_->mutex);
  if (auto kept = reserve_kept(impl_->reserve, impl_->options.reserve_bytes); !kept) return std::unexpected(kept.error());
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
  {
    // The stored mesh read again: its report too (which also repairs a
    // report that no longer decodes).
    StatementUse use(s.update_report);
    use.bind(1, id);
    use.bind(2, to_string(model.report.format));
    use.bind(3, static_cast<std::int64_t>(model.report.vertices));
    use.bind(4, static_cast<std::int64_t>(model.report.faces));
    use.bind_blob(5, encode_mesh_report(model.report));
    if (use.step() != SQLITE_DONE) return sqlite_error(s.db, "update mesh report");
  }
  return tx->commit();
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

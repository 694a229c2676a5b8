// The persistent model index: one SQLite database holding, per model,
// its metadata, mesh report, descriptors (one per method), a compact ranking
// row (what the snapshot loads) and, unless turned off, the uploaded mesh
// bytes so that descriptors can be rebuilt. Schema: schema.hpp.
//
// Thread rule: a Store owns one SQLite connection guarded by an internal mutex,
// so one Store may be shared by several threads, but its calls run one at a
// time. For reads in parallel with a writer open one Store per thread on the
// same file: the database is in WAL mode, so readers never wait for the writer
// and see only committed models. Several processes may write the same file;
// they wait for each other up to StoreOptions::busy_timeout.
//
// Errors: every SQLite failure is ErrorCode::database_error (database_busy
// when another connection held the lock past the busy timeout, disk_full when
// the disk had no room for a write) with SQLite's
// message and result code; a stored blob that fails validation is
// corrupt_record for that model.
// Nothing here throws.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/model/mesh_report.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch {
struct Analysis;
}

namespace topomatch::storage {

/// Stable id of a stored model (SQLite rowid, never reused after remove).
using ModelId = std::int64_t;

/// The key of a method's row in the descriptors table: "topo" (the paper's
/// descriptor, by its name from before the spectral method), "d2",
/// "spectral", "shapedna".
std::string_view descriptor_key(Method method) noexcept;

struct StoreOptions {
  bool keep_mesh = true;        ///< store uploaded mesh bytes (needed by reindex)
  bool read_only = false;       ///< open without write access (no migration: an old schema is an error)
  bool create = true;           ///< create the file when missing (ignored for ":memory:")
  std::chrono::milliseconds busy_timeout{10'000};  ///< how long to wait for another writer's lock
  /// Bytes kept allocated in the file `<db>-reserve` next to a writable
  /// database, so that a delete still has room for its journal when the disk
  /// is full: remove() gives the reserve back to the file system and retries
  /// when SQLite reports a full disk, and the reserve is made again by a
  /// later open, remove or put once there is room; put and put_all refuse
  /// (disk_full) while it cannot be, so that the next delete works too.
  /// 0: no reserve.
  std::uint64_t reserve_bytes = 8ull << 20;
};

/// One row of the model list: what GET /models and `topomatch models` show.
struct ModelSummary {
  ModelId id = 0;
  std::string name;                   ///< display name (file name without folder by default)
  std::optional<std::string> label;   ///< class label, when known
  MeshFormat format = MeshFormat::off;
  std::string sha256;                 ///< lower-case hex of the uploaded bytes (64 chars)
  std::uint64_t vertices = 0;         ///< of the cleaned mesh
  std::uint64_t faces = 0;            ///< of the cleaned mesh
  std::string created;                ///< UTC, ISO 8601 with milliseconds ("2026-12-14T17:30:00.123Z")
  bool has_mesh = false;              ///< the uploaded bytes are stored
};

/// Everything about one model except its descriptors and mesh bytes.
struct ModelRecord : ModelSummary {
  std::string metadata;  ///< free-form text given at ingest (the API stores JSON), may be empty
  MeshReport report;
};

/// What put() stores: the upload and what analyze() made of it.
struct NewModel {
  std::string name;
  std::optional<std::string> label;
  std::string metadata;
  std::string sha256;           ///< lower-case hex of mesh_bytes; new_model() fills it
  std::string mesh_bytes;       ///< the uploaded file as received (kept unless keep_mesh is false)
  MeshReport report;            ///< its format and sizes fill the summary columns
  Descriptor topo;
  std::optional<D2Descriptor> d2;
  std::optional<SpectralDescriptor> spectral;  ///< made with topo's points
  std::optional<ShapeDnaDescriptor> shapedna;
};

/// Builds a NewModel from an upload and its analysis (computes the SHA-256).
NewModel new_model(std::string name, std::string mesh_bytes, const Analysis& analysis,
                   std::optional<std::string> label = std::nullopt, std::string metadata = {});

struct PutResult {
  ModelId id = 0;
  bool existed = false;  ///< true: identical bytes were already stored; nothing was written
};

/// A page of the model list, ordered by ascending id.
struct ModelQuery {
  std::optional<std::string> label;  ///< only models with exactly this label
  std::optional<std::string> name{};   ///< only models whose name contains this (ASCII case-insensitive)
  std::uint64_t offset = 0;          ///< rows skipped (after `after`): O(offset) for SQLite
  /// Only ids above this one: the page after the one that ended at `after`,
  /// found through the primary key (or the label index) however deep.
  ModelId after = 0;
  std::uint64_t limit = 50;          ///< rows returned at most; must be in 1..max_page_size
  static constexpr std::uint64_t max_page_size = 1000;
};

struct ModelPage {
  std::vector<ModelSummary> models;
  std::uint64_t total = 0;  ///< rows matching the filter, all pages together
};

/// A label of the collection and how many models carry it.
struct LabelCount {
  std::optional<std::string> label;  ///< nullopt: the models without a label
  std::uint64_t models = 0;
};

/// One stored descriptor row, as stored (not decoded).
struct DescriptorInfo {
  std::string method;             ///< descriptor_key: "topo", "d2", "spectral", "shapedna"
  std::uint32_t format_version = 0;
  std::uint64_t bytes = 0;        ///< blob size
};

/// What the ranking snapshot needs of one model, streamed by scan_index().
/// The views are valid only during the callback.
struct IndexRow {
  ModelId id = 0;
  std::string_view name;
  std::optional<std::string_view> label;
  std::string_view signature_blob;       ///< encode_signature of the topo descriptor; empty if missing
  std::optional<std::string_view> d2_blob;
  std::optional<std::string_view> spectral_blob;  ///< encode_spectral_signature
  std::optional<std::string_view> shapedna_blob;  ///< encode_shapedna
};

/// One entry of the change log: model `id` was stored or rewritten ('put'),
/// or deleted.
struct Change {
  std::int64_t seq = 0;
  ModelId id = 0;
  bool removed = false;
};

/// The extraction options of a collection's topo descriptors: a query must be
/// described with them to be matched at all (ranking compares only
/// descriptors of equal bands).
struct CollectionOptions {
  DescriptorOptions options;  ///< the options most models were extracted with
  std::uint64_t models = 0;   ///< models whose descriptor has these options
  std::uint64_t others = 0;   ///< models whose descriptor has other options (a partial reindex)
  /// Models (of any options) whose descriptor has an older
  /// Descriptor::format_version than this build writes: still ranked, but
  /// their points were placed by an older extraction; `reindex` updates them.
  std::uint64_t outdated = 0;
  /// The options most spectral descriptors were made with; nullopt when no
  /// model has a readable one.
  std::optional<SpectralOptions> spectral;
  std::uint64_t spectral_missing = 0;   ///< models without a spectral descriptor (stored by an older build)
  std::uint64_t spectral_outdated = 0;  ///< of an older SpectralDescriptor::format_version
  std::uint64_t spectral_others = 0;    ///< of other spectral options than `spectral`
  std::uint64_t shapedna_missing = 0;   ///< models without a ShapeDNA descriptor
};

class Store {
public:
  /// Schema version written to PRAGMA user_version by this build. Opening an
  /// older database migrates it in one transaction; a newer one is refused
  /// (database_error) so that an old binary never damages a newer file.
  static constexpr int schema_version = 5;

  /// Opens (creating when allowed) the database at `path`, or an in-memory one
  /// for ":memory:" (private to this Store). Sets WAL, foreign keys and the
  /// busy timeout, then creates or migrates the schema. Errors: database_error.
  static Expected<Store> open(const std::filesystem::path& path, const StoreOptions& options = {});

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  /// Stores the model, its descriptors and (if keep_mesh) its bytes in one
  /// transaction: after a crash either all of it is there or none. When a model
  /// with the same sha256 exists, returns its id with existed = true and changes
  /// nothing (name, label and metadata of the first upload are kept).
  /// Precondition: model.sha256 is the hex SHA-256 of model.mesh_bytes (asserted
  /// in debug builds). Errors: descriptor_failed (a descriptor that would not
  /// read back: non-finite numbers, curvature sizes differing from bands),
  /// database_error.
  Expected<PutResult> put(const NewModel& model);

  /// The change log (schema.hpp, v4): entries after `seq`, oldest first, at
  /// most `limit`. Errors: database_error.
  Expected<std::vector<Change>> changes_since(std::int64_t seq, std::size_t limit = 100000);
  /// The newest change's seq (0 for none).
  Expected<std::int64_t> last_change();
  /// SQLite's PRAGMA data_version: changes when another connection commits.
  Expected<std::int64_t> data_version();
  /// One model's IndexRow (what scan_index gives), as owned strings.
  /// Errors: not_found, database_error.
  Expected<void> index_row(ModelId id, const std::function<void(const IndexRow&)>& row);

  /// put() of every model in one transaction: all stored or none (tools that
  /// write many models at once; one commit instead of one each).
  Expected<std::vector<PutResult>> put_all(std::span<const NewModel> models);

  /// Errors: not_found, corrupt_record (the stored mesh report fails validation).
  Expected<ModelRecord> get(ModelId id);
  /// The id of the model whose upload had this SHA-256 (hex), if any.
  Expected<std::optional<ModelId>> find_by_sha256(std::string_view sha256_hex);
  /// Errors: bad_parameter (limit outside 1..max_page_size).
  Expected<ModelPage> list(const ModelQuery& query = {});
  /// Every label with its model count, by label (bytewise), the unlabelled
  /// models last. Errors: database_error.
  Expected<std::vector<LabelCount>> labels();
  /// Deletes the model with its descriptors and mesh bytes; on a full disk
  /// too, using the reserve (StoreOptions::reserve_bytes). Errors: not_found,
  /// disk_full (no reserve left and no room), database_error.
  Expected<void> remove(ModelId id);
  Expected<std::uint64_t> count();

  /// The uploaded bytes; nullopt when they were not kept. Errors: not_found.
  Expected<std::optional<std::string>> mesh_bytes(ModelId id);
  /// Errors: not_found (no model, or no topo descriptor), corrupt_record.
  Expected<Descriptor> descriptor(ModelId id);
  /// Decodes everything stored for the model (every descriptor row and the
  /// ranking row) and checks they agree (the spectral signature is the
  /// spectral descriptor's), without keeping any of it: what reindex checks
  /// before it calls a model up to date. Errors: not_found, corrupt_record
  /// naming the first row that fails.
  Expected<void> validate(ModelId id);

  /// The descriptor rows of a model, ordered by method. Errors: not_found.
  Expected<std::vector<DescriptorInfo>> descriptors(ModelId id);

  /// The spectral descriptor. Errors: not_found (no model, or none stored
  /// for it), corrupt_record.
  Expected<SpectralDescriptor> spectral(ModelId id);

  /// Replaces every descriptor of the model and its mesh report (format,
  /// counts) in one transaction (reindex): those of `model`, made from the
  /// stored mesh again (its other fields are not used). Errors: not_found,
  /// descriptor_failed (as put).
  Expected<void> replace_descriptors(ModelId id, const NewModel& model);

  /// The options the stored topo descriptors were made with,
  /// read from each blob's head in one read transaction; the most common ones
  /// when they differ (ties: the ones of the lowest model id). nullopt when no
  /// model has a readable topo descriptor. Errors: database_error.
  Expected<std::optional<CollectionOptions>> collection_options();

  /// Every model id, ascending.
  Expected<std::vector<ModelId>> ids();
  /// Calls `row` once per model, ascending id, inside one read transaction (a
  /// consistent view even while another connection writes). Returns the number
  /// of rows visited. `row` must not call this Store. Errors: database_error.
  Expected<std::uint64_t> scan_index(const std::function<void(const IndexRow&)>& row);

  /// The file opened ("" for ":memory:").
  const std::filesystem::path& path() const noexcept;
  const StoreOptions& options() const noexcept;

private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomatch::storage

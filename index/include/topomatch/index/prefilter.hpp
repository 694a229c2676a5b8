// The spectral method's prefilter: each model's three global terms as one
// fixed-length vector in an approximate nearest-neighbour graph (hnswlib's
// HNSW) whose distance is exactly the method's fused distance D, so that the
// graph's nearest neighbours are the ranking's best candidates. The Index
// re-ranks those candidates exactly (docs/scaling.md).
//
// The graph lives in a file next to the database (`<db>.prefilter`, with a
// `.meta` header holding a format version, the vector layout and a checksum
// of the graph file). It is never the only copy of anything: at open it is
// checked against its header, then reconciled with the snapshot loaded from
// SQLite (models missing from it are added, models no longer stored are
// deleted, vectors that differ are replaced), and rebuilt from the snapshot
// when missing, stale or corrupt. All member functions are thread-safe.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/index/store_types.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace topomatch::index {

struct SnapshotData;

struct PrefilterOptions {
  bool enabled = true;
  /// Candidates re-ranked exactly per search, unless the search says otherwise.
  std::size_t candidates = 256;
  /// Below this many models every search is exhaustive: exact, and about as fast.
  std::size_t min_models = 4096;
  std::size_t m = 32;                 ///< HNSW links per node
  std::size_t ef_construction = 200;  ///< HNSW build-time beam width
  unsigned threads = 0;               ///< building from scratch; 0 = hardware concurrency
};

/// The global vector of a signature: the log spectrum, the ShapeDNA
/// eigenvalues and the HKS distribution, each block scaled so that
/// L1 + L2 + L1 of the three blocks is 3 D_canonical (spectral_similarity.hpp);
/// then 1 where the signature has an affine copy (else 0) and the affine
/// copy's three blocks, scaled the same way, so that prefilter_distance is
/// 3 min(D_canonical, D_affine) = 3 D, as ranking compares.
inline constexpr std::size_t prefilter_dimensions =
    (default_eigenpairs + shapedna_term_eigenvalues + hks_distribution_floats) + 1 +
    (affine_eigenpairs + shapedna_term_eigenvalues + hks_distribution_floats);
/// nullopt when the signature has other lengths (another build's options).
std::optional<std::vector<float>> prefilter_vector(const SpectralSignature& s, const SpectralCalibration& c = {});
/// 3 D between two prefilter vectors (what the graph is built on).
float prefilter_distance(const float* a, const float* b) noexcept;

/// The 64-bit checksum the `.meta` header holds for the graph file, of any
/// file (nullopt when it cannot be read). Its value for given bytes never
/// changes: files written by earlier builds must keep loading.
std::optional<std::uint64_t> prefilter_file_checksum(const std::filesystem::path& file);

/// What opening found and did, for the start-up log and tests.
struct PrefilterReport {
  bool loaded = false;          ///< the file was read (and checked)
  bool built = false;           ///< built from the snapshot instead
  std::string why_built;        ///< "missing", "corrupt: ...", ...
  std::size_t added = 0;        ///< reconciliation: models the file lacked
  std::size_t removed = 0;      ///< models the file had that are no longer stored
  std::size_t replaced = 0;     ///< vectors that differed from the stored descriptor's
  double seconds = 0.0;
};

class Prefilter {
public:
  /// Loads `file` (empty path: in memory only), checks it and reconciles it
  /// with `data`'s spectral signatures, or builds it from them. Errors:
  /// internal_error (out of memory while building).
  static Expected<Prefilter> open(const std::filesystem::path& file, const SnapshotData& data,
                                  const PrefilterOptions& options = {}, PrefilterReport* report = nullptr);

  /// open() in two halves, so that the file can be read and checked while
  /// the snapshot loads: preload never fails (a file that does not check or
  /// load is rebuilt by reconcile), reconcile needs the snapshot.
  static Prefilter preload(const std::filesystem::path& file, const PrefilterOptions& options = {},
                           PrefilterReport* report = nullptr);
  Expected<void> reconcile(const SnapshotData& data, PrefilterReport* report = nullptr);

  Prefilter(Prefilter&&) noexcept;
  Prefilter& operator=(Prefilter&&) noexcept;
  ~Prefilter();

  /// Adds or replaces a model; a signature of other lengths is left out.
  void add(ModelId id, const SpectralSignature& signature);
  void remove(ModelId id);
  /// The `n` nearest models to the query by D as the graph finds them,
  /// nearest first; fewer when fewer are held. A query with an affine copy
  /// is searched twice, by D and by D_canonical alone, and gets the union
  /// (up to 2n, D's first): D, the smaller of two metrics, is none, and a
  /// greedy walk by D can settle among models that are near only by their
  /// affine copies and miss the query's canonical neighbours. Empty when the
  /// query has other lengths.
  std::vector<ModelId> candidates(const SpectralSignature& query, std::size_t n) const;

  /// Writes the graph and its header (to temporary names, then renamed, the
  /// header last), when anything changed since it was loaded or last saved.
  /// Errors: io_error.
  Expected<void> save();
  std::size_t size() const;           ///< models held (deleted ones not counted)
  std::size_t memory_bytes() const;   ///< the graph and its vectors
  const PrefilterOptions& options() const noexcept;
  const std::filesystem::path& file() const noexcept;

private:
  struct State;
  explicit Prefilter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// `<db>.prefilter` for a database file; empty for an in-memory database.
std::filesystem::path prefilter_file_for(const std::filesystem::path& database);

}  // namespace topomatch::index

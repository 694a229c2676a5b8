// The HNSW prefilter of prefilter.hpp: hnswlib with a distance of our own
// (the spectral method's D), its file with a checked header, and the
// reconciliation with the snapshot that makes the file a cache, not a copy.
#include "topomatch/storage/prefilter.hpp"

#include "topomatch/storage/snapshot.hpp"

#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <shared_mutex>
#include <thread>
#include <unordered_set>

namespace topomatch::storage {
namespace {

constexpr std::size_t spectrum_floats = 60, shapedna_floats = 30, hks_floats = 48;
static_assert(spectrum_floats + shapedna_floats + hks_floats == prefilter_dimensions);

constexpr std::uint32_t meta_magic = 0x46504d54;  // "TMPF"
/// Bump when the vector layout or the file's meaning changes.
constexpr std::uint32_t meta_version = 1;

/// hnswlib calls the distance through a plain function pointer with a
/// parameter block; getDataByLabel reads the block's first size_t as the
/// dimension, so it comes first.
struct SpaceParams {
  std::size_t dimensions = prefilter_dimensions;
};

float distance_fn(const void* a, const void* b, const void*) {
  return prefilter_distance(static_cast<const float*>(a), static_cast<const float*>(b));
}

class SpectralSpace final : public hnswlib::SpaceInterface<float> {
public:
  size_t get_data_size() override { return prefilter_dimensions * sizeof(float); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return distance_fn; }
  void* get_dist_func_param() override { return &params_; }

private:
  SpaceParams params_;
};

/// A 64-bit checksum of a file's bytes (not cryptographic: it detects a torn
/// or damaged file, which is all the header needs). Words are mixed with a
/// multiply and a rotation; the tail byte by byte.
std::optional<std::uint64_t> file_checksum(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    std::size_t i = 0;
    for (; i + 8 <= got; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, buffer.data() + i, 8);
      h = std::rotl((h ^ w) * 0xff51afd7ed558ccdULL, 29);
    }
    for (; i < got; ++i) h = (h ^ static_cast<unsigned char>(buffer[i])) * 0x100000001b3ULL;
  }
  if (in.bad()) return std::nullopt;
  return h ^ (h >> 31);
}

struct Meta {
  std::uint32_t magic = meta_magic;
  std::uint32_t version = meta_version;
  std::uint32_t dimensions = prefilter_dimensions;
  std::uint32_t reserved = 0;
  std::uint64_t layout = 0;  ///< hash of the constants the vectors are scaled by
  std::uint64_t graph_bytes = 0;
  std::uint64_t graph_checksum = 0;
};

std::uint64_t layout_of(const SpectralCalibration& c) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const double x : {c.spectrum, c.shapedna, c.hks}) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, 8);
    h = (h ^ bits) * 0x100000001b3ULL;
  }
  return h;
}

std::filesystem::path meta_file(const std::filesystem::path& graph) {
  auto p = graph;
  p += ".meta";
  return p;
}

/// The header, if it is one of ours for this layout and matches the graph
/// file; otherwise why not.
std::optional<std::string> check_file(const std::filesystem::path& graph, const SpectralCalibration& c) {
  std::error_code ec;
  if (!std::filesystem::exists(graph, ec)) return "missing";
  std::ifstream in(meta_file(graph), std::ios::binary);
  Meta m;
  if (!in || !in.read(reinterpret_cast<char*>(&m), sizeof m)) return "its header is missing or short";
  if (m.magic != meta_magic || m.version != meta_version || m.dimensions != prefilter_dimensions)
    return "its header is of another format";
  if (m.layout != layout_of(c)) return "it was built with other constants";
  const auto size = std::filesystem::file_size(graph, ec);
  if (ec || size != m.graph_bytes) return "its size does not match its header";
  const auto sum = file_checksum(graph);
  if (!sum || *sum != m.graph_checksum) return "its checksum does not match its header";
  return std::nullopt;
}

using Graph = hnswlib::HierarchicalNSW<float>;

}  // namespace

std::optional<std::vector<float>> prefilter_vector(const SpectralSignature& s, const SpectralCalibration& c) {
  if (s.log_spectrum.size() != spectrum_floats || s.eigenvalues.size() != shapedna_floats || s.hks.size() != hks_floats)
    return std::nullopt;
  std::vector<float> v;
  v.reserve(prefilter_dimensions);
  // D = (mean|dlog| / c1 + L2((da_i)/i) / c2 + mean|dhks| / c3) / 3.
  const double a = 1.0 / (static_cast<double>(spectrum_floats) * c.spectrum);
  for (const float x : s.log_spectrum) v.push_back(static_cast<float>(x * a));
  for (std::size_t i = 0; i < shapedna_floats; ++i)
    v.push_back(static_cast<float>(s.eigenvalues[i] / (static_cast<double>(i + 1) * c.shapedna)));
  const double h = 1.0 / (static_cast<double>(hks_floats) * c.hks);
  for (const float x : s.hks) v.push_back(static_cast<float>(x * h));
  return v;
}

float prefilter_distance(const float* a, const float* b) noexcept {
  float l1 = 0.0f, l2 = 0.0f;
  for (std::size_t i = 0; i < spectrum_floats; ++i) l1 += std::fabs(a[i] - b[i]);
  for (std::size_t i = spectrum_floats; i < spectrum_floats + shapedna_floats; ++i) {
    const float d = a[i] - b[i];
    l2 += d * d;
  }
  for (std::size_t i = spectrum_floats + shapedna_floats; i < prefilter_dimensions; ++i) l1 += std::fabs(a[i] - b[i]);
  return l1 + std::sqrt(l2);
}

std::filesystem::path prefilter_file_for(const std::filesystem::path& database) {
  if (database.empty()) return {};
  auto p = database;
  p += ".prefilter";
  return p;
}

struct Prefilter::State {
  std::filesystem::path file;
  PrefilterOptions options;
  SpectralCalibration constants;
  SpectralSpace space;
  std::unique_ptr<Graph> graph;
  /// Shared by searches, exclusive for changes: hnswlib allows concurrent
  /// inserts and searches, but not deletes or a resize beside them.
  mutable std::shared_mutex mutex;
  std::atomic<bool> dirty{false};
  PrefilterReport report;

  /// Room for `more` new nodes (doubling), under the exclusive lock.
  void reserve(std::size_t more) {
    const std::size_t need = graph->cur_element_count + more;
    if (need <= graph->max_elements_) return;
    graph->resizeIndex(std::max(need, graph->max_elements_ * 2));
  }

  /// Adds or replaces; false when the graph held this vector already.
  bool put(ModelId id, const std::vector<float>& v) {
    const auto label = static_cast<hnswlib::labeltype>(id);
    const auto it = graph->label_lookup_.find(label);
    if (it != graph->label_lookup_.end()) {
      const float* stored = reinterpret_cast<const float*>(graph->getDataByInternalId(it->second));
      const bool deleted = graph->isMarkedDeleted(it->second);
      if (!deleted && std::memcmp(stored, v.data(), v.size() * sizeof(float)) == 0) return false;
    } else {
      reserve(1);
    }
    graph->addPoint(v.data(), label);
    dirty = true;
    return true;
  }

  void erase(ModelId id) {
    const auto it = graph->label_lookup_.find(static_cast<hnswlib::labeltype>(id));
    if (it == graph->label_lookup_.end() || graph->isMarkedDeleted(it->second)) return;
    graph->markDelete(static_cast<hnswlib::labeltype>(id));
    dirty = true;
  }
};

Prefilter::Prefilter(std::unique_ptr<State> state) : state_(std::move(state)) {}
Prefilter::Prefilter(Prefilter&&) noexcept = default;
Prefilter& Prefilter::operator=(Prefilter&&) noexcept = default;
Prefilter::~Prefilter() = default;

Prefilter Prefilter::preload(const std::filesystem::path& file, const PrefilterOptions& options, PrefilterReport* report) {
  const auto start = std::chrono::steady_clock::now();
  auto state = std::make_unique<State>();
  state->file = file;
  state->options = options;
  state->report.why_built = file.empty() ? "in memory" : "";
  if (!file.empty()) {
    if (auto why = check_file(file, state->constants)) {
      state->report.why_built = *why;
    } else {
      try {
        state->graph = std::make_unique<Graph>(&state->space, file.string(), false, 0);
        // hnswlib 0.6.2's loading constructor leaves the deleted count
        // uninitialised before adding to it: count again.
        state->graph->num_deleted_ = 0;
        for (std::size_t i = 0; i < state->graph->cur_element_count; ++i)
          if (state->graph->isMarkedDeleted(static_cast<hnswlib::tableint>(i))) ++state->graph->num_deleted_;
        state->report.loaded = true;
      } catch (const std::exception& e) {
        state->graph.reset();
        state->report.why_built = std::string("it does not load: ") + e.what();
      }
    }
  }
  state->report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = state->report;
  return Prefilter(std::move(state));
}

Expected<void> Prefilter::reconcile(const SnapshotData& data, PrefilterReport* report) {
  const auto start = std::chrono::steady_clock::now();
  State* state = state_.get();
  PrefilterReport& r = state->report;
  const PrefilterOptions& options = state->options;
  // What the graph must hold: every stored model with a signature of this
  // build's lengths.
  std::vector<std::pair<ModelId, std::vector<float>>> wanted;
  wanted.reserve(data.with_spectral);
  data.for_each([&](const SnapshotRef& ref) {
    if (const SpectralSignature* s = ref.spectral())
      if (auto v = prefilter_vector(*s, state->constants)) wanted.emplace_back(ref.id(), std::move(*v));
  });

  try {
    if (state->graph) {
      // Reconcile: the snapshot (SQLite) is the truth.
      state->reserve(wanted.size() > state->graph->cur_element_count ? wanted.size() - state->graph->cur_element_count : 0);
      std::unordered_set<hnswlib::labeltype> keep;
      keep.reserve(wanted.size());
      for (const auto& [id, v] : wanted) {
        keep.insert(static_cast<hnswlib::labeltype>(id));
        const auto it = state->graph->label_lookup_.find(static_cast<hnswlib::labeltype>(id));
        const bool had = it != state->graph->label_lookup_.end() && !state->graph->isMarkedDeleted(it->second);
        if (state->put(id, v)) ++(had ? r.replaced : r.added);
      }
      std::vector<hnswlib::labeltype> gone;
      for (const auto& [label, internal] : state->graph->label_lookup_)
        if (!keep.contains(label) && !state->graph->isMarkedDeleted(internal)) gone.push_back(label);
      for (const auto label : gone) state->erase(static_cast<ModelId>(label));
      r.removed = gone.size();
      // Deleted nodes keep their slots (hnswlib 0.6 cannot reuse them): past
      // a quarter of the graph, build it again.
      if (state->graph->num_deleted_ * 4 > state->graph->cur_element_count) {
        r.why_built = "a quarter of its nodes were deleted";
        state->graph.reset();
        r.loaded = false;
      }
    }
    if (!state->graph) {
      r.built = true;
      state->graph = std::make_unique<Graph>(&state->space, std::max<std::size_t>(wanted.size() + 1024, 1024),
                                             options.m, options.ef_construction);
      // hnswlib inserts concurrently; the first one alone sets the entry point.
      const unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
      std::atomic<std::size_t> next{0};
      const auto work = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < wanted.size();)
          state->graph->addPoint(wanted[i].second.data(), static_cast<hnswlib::labeltype>(wanted[i].first));
      };
      if (!wanted.empty()) {
        state->graph->addPoint(wanted[0].second.data(), static_cast<hnswlib::labeltype>(wanted[0].first));
        next = 1;
      }
      std::vector<std::thread> pool;
      for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
      work();
      for (auto& t : pool) t.join();
      state->dirty = true;
    }
    state->graph->setEf(16);  // searches ask for their own count, which hnswlib uses when larger
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("prefilter: ") + e.what());
  }
  r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = r;
  return {};
}

Expected<Prefilter> Prefilter::open(const std::filesystem::path& file, const SnapshotData& data,
                                    const PrefilterOptions& options, PrefilterReport* report) {
  Prefilter p = preload(file, options, report);
  if (auto ok = p.reconcile(data, report); !ok) return std::unexpected(ok.error());
  return p;
}

void Prefilter::add(ModelId id, const SpectralSignature& signature) {
  auto v = prefilter_vector(signature, state_->constants);
  if (!v) return;
  std::unique_lock lock(state_->mutex);
  state_->put(id, *v);
}

void Prefilter::remove(ModelId id) {
  std::unique_lock lock(state_->mutex);
  state_->erase(id);
}

std::vector<ModelId> Prefilter::candidates(const SpectralSignature& query, std::size_t n) const {
  const auto v = prefilter_vector(query, state_->constants);
  std::vector<ModelId> out;
  if (!v || n == 0) return out;
  std::shared_lock lock(state_->mutex);
  auto found = state_->graph->searchKnn(v->data(), n);
  out.resize(found.size());
  for (std::size_t i = found.size(); i-- > 0;) {  // the queue pops the farthest first
    out[i] = static_cast<ModelId>(found.top().second);
    found.pop();
  }
  return out;
}

Expected<void> Prefilter::save() {
  if (state_->file.empty() || !state_->dirty) return {};
  std::unique_lock lock(state_->mutex);
  const auto graph_tmp = std::filesystem::path(state_->file.string() + ".tmp");
  const auto meta_tmp = std::filesystem::path(meta_file(state_->file).string() + ".tmp");
  const auto fail = [&](const std::string& what) -> Expected<void> {
    std::error_code ec;
    std::filesystem::remove(graph_tmp, ec);
    std::filesystem::remove(meta_tmp, ec);
    return make_error(ErrorCode::io_error, "prefilter " + state_->file.string() + ": " + what);
  };
  try {
    state_->graph->saveIndex(graph_tmp.string());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::error_code ec;
  Meta m;
  m.layout = layout_of(state_->constants);
  m.graph_bytes = std::filesystem::file_size(graph_tmp, ec);
  const auto sum = file_checksum(graph_tmp);
  if (ec || !sum) return fail("cannot read back what was written");
  m.graph_checksum = *sum;
  {
    std::ofstream out(meta_tmp, std::ios::binary | std::ios::trunc);
    if (!out.write(reinterpret_cast<const char*>(&m), sizeof m) || !out.flush()) return fail("cannot write the header");
  }
  // The graph first, then its header: a crash between the two leaves a
  // header that does not match, which the next open rebuilds from.
  std::filesystem::rename(graph_tmp, state_->file, ec);
  if (ec) return fail(ec.message());
  std::filesystem::rename(meta_tmp, meta_file(state_->file), ec);
  if (ec) return fail(ec.message());
  state_->dirty = false;
  return {};
}

std::size_t Prefilter::size() const {
  std::shared_lock lock(state_->mutex);
  return state_->graph->cur_element_count - state_->graph->num_deleted_;
}

std::size_t Prefilter::memory_bytes() const {
  std::shared_lock lock(state_->mutex);
  const Graph& g = *state_->graph;
  std::size_t bytes = g.max_elements_ * g.size_data_per_element_;
  for (std::size_t i = 0; i < g.cur_element_count; ++i) bytes += g.element_levels_[i] > 0 ? g.size_links_per_element_ * g.element_levels_[i] : 0;
  bytes += g.label_lookup_.size() * (sizeof(hnswlib::labeltype) + sizeof(hnswlib::tableint) + 2 * sizeof(void*));
  bytes += g.max_elements_ * (sizeof(void*) + sizeof(int) + sizeof(std::mutex));
  return bytes;
}

const PrefilterOptions& Prefilter::options() const noexcept { return state_->options; }
const std::filesystem::path& Prefilter::file() const noexcept { return state_->file; }

}  // namespace topomatch::storage

// The HNSW prefilter of prefilter.hpp: hnswlib with a distance of our own
// (the spectral method's D), its file with a checked header, and the
// reconciliation with the snapshot that makes the file a cache, not a copy.
#include "topomatch/index/prefilter.hpp"

#include "topomatch/index/snapshot.hpp"

#include "checksum.hpp"

#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <shared_mutex>
#include <thread>
#include <variant>

#include <sys/mman.h>

namespace topomatch::index {
namespace {

constexpr std::size_t spectrum_floats = default_eigenpairs, shapedna_floats = shapedna_term_eigenvalues,
                      hks_floats = hks_distribution_floats;
constexpr std::size_t affine_spectrum_floats = affine_eigenpairs, affine_shapedna_floats = shapedna_term_eigenvalues;
constexpr std::size_t canonical_floats = spectrum_floats + shapedna_floats + hks_floats;
/// The affine copy's flag, then its blocks.
constexpr std::size_t affine_flag = canonical_floats, affine_start = canonical_floats + 1;
static_assert(affine_start + affine_spectrum_floats + affine_shapedna_floats + hks_floats == prefilter_dimensions);

constexpr std::uint32_t meta_magic = 0x46504d54;  // "TMPF"
/// Bump when the vector layout or the file's meaning changes.
constexpr std::uint32_t meta_version = 2;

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

std::optional<std::uint64_t> file_checksum(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  Checksum sum;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    sum.add(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return std::nullopt;
  return sum.value();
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
/// file's size; otherwise why not. The checksum is checked as the graph is
/// read (read_graph).
std::variant<Meta, std::string> check_header(const std::filesystem::path& graph, const SpectralCalibration& c) {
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
  return m;
}

using Graph = hnswlib::HierarchicalNSW<float>;

/// Asks for transparent huge pages on the whole 2 MiB pages inside a large
/// block before it is first written: the graph's node array is hundreds of
/// MB at a million models, and faulting it in 4 KiB pages is most of its
/// load time on a virtual machine. A hint; nothing depends on it.
void prefer_huge_pages(void* p, std::size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t huge = 2u << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// Reads exactly the file's bytes, checksumming them as they pass.
class GraphReader {
public:
  GraphReader(const std::filesystem::path& file, std::uint64_t bytes) : left_(bytes) {
    in_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    in_.open(file, std::ios::binary);
  }
  bool open() const { return in_.is_open(); }
  /// False when the file ends early or cannot be read.
  bool read(void* p, std::size_t n) {
    if (n > left_) return false;
    if (!in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n))) return false;
    sum_.add(static_cast<const char*>(p), n);
    left_ -= n;
    return true;
  }
  template <class T>
  bool pod(T& value) { return read(&value, sizeof value); }
  std::uint64_t left() const noexcept { return left_; }
  std::uint64_t checksum() const noexcept { return sum_.value(); }

private:
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  std::ifstream in_;
  std::uint64_t left_;
  Checksum sum_;
};

/// hnswlib 0.6.2's loadIndex in one checked pass: the file is what
/// HierarchicalNSW::saveIndex writes, read into the same fields loadIndex
/// fills. Ours because loadIndex walks the file twice with two seek system
/// calls per node, slow at a million nodes, where the header's checksum
/// already guards the bytes; the fields must be kept in
/// step with the Debian package's version (the round-trip tests fail if
/// they drift). Returns the graph or why it does not load.
std::variant<std::unique_ptr<Graph>, std::string> read_graph(const std::filesystem::path& file, const Meta& meta,
                                                             hnswlib::SpaceInterface<float>& space) {
  GraphReader in(file, meta.graph_bytes);
  if (!in.open()) return std::string("it cannot be opened");
  std::size_t offset_level0 = 0, max_elements = 0, count = 0, per_element = 0, label_offset = 0, offset_data = 0;
  int max_level = 0;
  hnswlib::tableint enter = 0;
  std::size_t max_m = 0, max_m0 = 0, m = 0, ef_construction = 0;
  double mult = 0.0;
  const bool header = in.pod(offset_level0) && in.pod(max_elements) && in.pod(count) && in.pod(per_element) &&
                      in.pod(label_offset) && in.pod(offset_data) && in.pod(max_level) && in.pod(enter) &&
                      in.pod(max_m) && in.pod(max_m0) && in.pod(m) && in.pod(mult) && in.pod(ef_construction);
  if (!header) return std::string("it is shorter than its header");
  const std::size_t data_size = space.get_data_size();
  const std::size_t links0 = max_m0 * sizeof(hnswlib::tableint) + sizeof(hnswlib::linklistsizeint);
  const std::size_t links = max_m * sizeof(hnswlib::tableint) + sizeof(hnswlib::linklistsizeint);
  const bool sane = m > 0 && m <= 4096 && max_m == m && max_m0 == 2 * m && offset_level0 == 0 && offset_data == links0 &&
                    label_offset == links0 + data_size && per_element == label_offset + sizeof(hnswlib::labeltype) &&
                    count <= max_elements && count < (std::size_t{1} << 30) && mult > 0.0 &&
                    (count == 0 ? max_level == -1 : (max_level >= 0 && max_level < 64 && enter < count)) &&
                    count * per_element <= in.left();
  if (!sane) return std::string("its graph header is not one this build writes");
  // Room for the nodes it holds and some more (reserve() grows it later),
  // whatever spare room the file claims: nothing is allocated by a number
  // the checksum has not vouched for yet beyond what the file's size allows.
  max_elements = std::min(max_elements, count + std::max<std::size_t>(1024, count / 8));

  auto g = std::make_unique<Graph>(&space);  // the empty constructor initialises nothing: set every field
  g->data_level0_memory_ = nullptr;
  g->linkLists_ = nullptr;
  g->visited_list_pool_ = nullptr;
  g->cur_element_count = 0;  // raised node by node as their link lists are read
  g->num_deleted_ = 0;
  g->metric_distance_computations = 0;
  g->metric_hops = 0;
  g->offsetLevel0_ = offset_level0;
  g->max_elements_ = max_elements;
  g->size_data_per_element_ = per_element;
  g->label_offset_ = label_offset;
  g->offsetData_ = offset_data;
  g->maxlevel_ = max_level;
  g->enterpoint_node_ = enter;
  g->maxM_ = max_m;
  g->maxM0_ = max_m0;
  g->M_ = m;
  g->mult_ = mult;
  g->revSize_ = 1.0 / mult;
  g->ef_construction_ = ef_construction;
  g->ef_ = 10;
  g->data_size_ = data_size;
  g->fstdistfunc_ = space.get_dist_func();
  g->dist_func_param_ = space.get_dist_func_param();
  g->size_links_per_element_ = links;
  g->size_links_level0_ = links0;

  const std::size_t level0_bytes = std::max<std::size_t>(max_elements * per_element, 1);
  g->data_level0_memory_ = static_cast<char*>(std::malloc(level0_bytes));
  g->linkLists_ = static_cast<char**>(std::calloc(std::max<std::size_t>(max_elements, 1), sizeof(char*)));
  if (!g->data_level0_memory_ || !g->linkLists_) throw std::bad_alloc();
  prefer_huge_pages(g->data_level0_memory_, level0_bytes);
  g->element_levels_.assign(max_elements, 0);
  std::vector<std::mutex>(max_elements).swap(g->link_list_locks_);
  std::vector<std::mutex>(Graph::max_update_element_locks).swap(g->link_list_update_locks_);
  g->visited_list_pool_ = new hnswlib::VisitedListPool(1, static_cast<int>(max_elements));
  if (!in.read(g->data_level0_memory_, count * per_element)) return std::string("it ends inside its nodes");

  g->label_lookup_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    hnswlib::linklistsizeint bytes = 0;
    if (!in.pod(bytes)) return std::string("it ends inside its link lists");
    if (bytes % links != 0 || bytes / links > static_cast<std::size_t>(max_level))
      return std::string("a link list has an impossible size");
    // Counted before its links are allocated: the destructor frees a node's
    // links once its level is set, and its level is 0 until then.
    g->cur_element_count = i + 1;
    if (bytes != 0) {
      g->linkLists_[i] = static_cast<char*>(std::malloc(bytes));
      if (!g->linkLists_[i]) throw std::bad_alloc();
      g->element_levels_[i] = static_cast<int>(bytes / links);
      if (!in.read(g->linkLists_[i], bytes)) return std::string("it ends inside its link lists");
    }
    const auto label = g->getExternalLabel(static_cast<hnswlib::tableint>(i));
    if (!g->label_lookup_.emplace(label, static_cast<hnswlib::tableint>(i)).second)
      return std::string("it holds a model twice");
    if (g->isMarkedDeleted(static_cast<hnswlib::tableint>(i))) ++g->num_deleted_;
  }
  if (count > 0 && g->element_levels_[enter] != max_level) return std::string("its entry point is not on its top level");
  if (in.left() != 0) return std::string("it has bytes past its link lists");
  if (in.checksum() != meta.graph_checksum) return std::string("its checksum does not match its header");
  return g;
}

/// Whether a signature has this build's lengths, so that it has a vector.
bool has_prefilter_lengths(const SpectralSignature& s) noexcept {
  return s.log_spectrum.size() == spectrum_floats && s.eigenvalues.size() == shapedna_floats &&
         s.hks.size() == hks_floats &&
         (!s.has_affine() || (s.affine_log_spectrum.size() == affine_spectrum_floats &&
                              s.affine_eigenvalues.size() == affine_shapedna_floats && s.affine_hks.size() == hks_floats));
}

/// One copy's three blocks into `out`: L1 + L2 + L1 between two is 3 D of that copy.
float* write_blocks(float* out, const std::vector<float>& log_spectrum, const std::vector<float>& eigenvalues,
                    const std::vector<float>& hks, const SpectralCalibration& c) noexcept {
  const double a = 1.0 / (static_cast<double>(log_spectrum.size()) * c.spectrum);
  for (const float x : log_spectrum) *out++ = static_cast<float>(x * a);
  for (std::size_t i = 0; i < eigenvalues.size(); ++i)
    *out++ = static_cast<float>(eigenvalues[i] / (static_cast<double>(i + 1) * c.shapedna));
  const double h = 1.0 / (static_cast<double>(hks.size()) * c.hks);
  for (const float x : hks) *out++ = static_cast<float>(x * h);
  return out;
}

/// L1 + L2 + L1 of one copy's blocks (`spectrum` floats first), given up
/// (returning a value at least `give_up`) once the L1 parts reach it.
float blocks_distance(const float* a, const float* b, std::size_t spectrum, std::size_t shapedna, std::size_t hks,
                      float give_up) noexcept {
  float l1 = 0.0f, l2 = 0.0f;
  for (std::size_t i = spectrum + shapedna; i < spectrum + shapedna + hks; ++i) l1 += std::fabs(a[i] - b[i]);
  if (l1 >= give_up) return l1;
  for (std::size_t i = 0; i < spectrum; ++i) l1 += std::fabs(a[i] - b[i]);
  if (l1 >= give_up) return l1;
  for (std::size_t i = spectrum; i < spectrum + shapedna; ++i) {
    const float d = a[i] - b[i];
    l2 += d * d;
  }
  return l1 + std::sqrt(l2);
}

/// prefilter_vector into `v`; false when the lengths differ.
bool prefilter_vector_into(const SpectralSignature& s, const SpectralCalibration& c, std::span<float> v) noexcept {
  if (!has_prefilter_lengths(s) || v.size() != prefilter_dimensions) return false;
  // D = (mean|dlog| / c1 + L2((da_i)/i) / c2 + mean|dhks| / c3) / 3, per copy.
  float* out = write_blocks(v.data(), s.log_spectrum, s.eigenvalues, s.hks, c);
  *out++ = s.has_affine() ? 1.0f : 0.0f;
  if (s.has_affine()) write_blocks(out, s.affine_log_spectrum, s.affine_eigenvalues, s.affine_hks, c);
  else std::fill(out, v.data() + v.size(), 0.0f);
  return true;
}

/// A new graph of every ref's vector, built on all cores. Throws what
/// hnswlib throws (out of memory), after joining its threads.
std::unique_ptr<Graph> build_graph(SpectralSpace& space, const std::vector<SnapshotRef>& refs,
                                   const SpectralCalibration& constants, const PrefilterOptions& options) {
  auto graph = std::make_unique<Graph>(&space, refs.size() + 1024, options.m, options.ef_construction);
  const auto insert = [&](const SnapshotRef& ref) {
    std::array<float, prefilter_dimensions> v;
    prefilter_vector_into(*ref.spectral(), constants, v);
    graph->addPoint(v.data(), static_cast<hnswlib::labeltype>(ref.id()));
  };
  // hnswlib inserts concurrently; the first one alone sets the entry point.
  if (!refs.empty()) insert(refs[0]);
  std::atomic<std::size_t> next{1};
  std::mutex failed_mutex;
  std::exception_ptr failed;
  const auto work = [&] {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < refs.size();) insert(refs[i]);
    } catch (...) {
      next = refs.size();  // the others stop too
      std::lock_guard lock(failed_mutex);
      if (!failed) failed = std::current_exception();
    }
  };
  const unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }
  if (failed) std::rethrow_exception(failed);
  return graph;
}

}  // namespace

std::optional<std::vector<float>> prefilter_vector(const SpectralSignature& s, const SpectralCalibration& c) {
  std::vector<float> v(prefilter_dimensions);
  if (!prefilter_vector_into(s, c, v)) return std::nullopt;
  return v;
}

float prefilter_distance(const float* a, const float* b) noexcept {
  const float canonical = blocks_distance(a, b, spectrum_floats, shapedna_floats, hks_floats,
                                          std::numeric_limits<float>::infinity());
  if (a[affine_flag] == 0.0f || b[affine_flag] == 0.0f) return canonical;
  return std::min(canonical, blocks_distance(a + affine_start, b + affine_start, affine_spectrum_floats,
                                             affine_shapedna_floats, hks_floats, canonical));
}

std::optional<std::uint64_t> prefilter_file_checksum(const std::filesystem::path& file) { return file_checksum(file); }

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

  enum class Put { unchanged, added, replaced };

  /// Adds the vector, or replaces a live node's that differs (a deleted
  /// node's counts as added).
  Put put(ModelId id, std::span<const float> v) {
    const auto label = static_cast<hnswlib::labeltype>(id);
    const auto it = graph->label_lookup_.find(label);
    Put done = Put::added;
    if (it != graph->label_lookup_.end()) {
      if (!graph->isMarkedDeleted(it->second)) {
        const float* stored = reinterpret_cast<const float*>(graph->getDataByInternalId(it->second));
        if (std::memcmp(stored, v.data(), v.size() * sizeof(float)) == 0) return Put::unchanged;
        done = Put::replaced;
      }
    } else {
      reserve(1);
    }
    graph->addPoint(v.data(), label);
    dirty = true;
    return done;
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
    auto header = check_header(file, state->constants);
    if (auto* why = std::get_if<std::string>(&header)) {
      state->report.why_built = *why;
    } else {
      try {
        auto graph = read_graph(file, std::get<Meta>(header), state->space);
        if (auto* g = std::get_if<std::unique_ptr<Graph>>(&graph)) {
          state->graph = std::move(*g);
          state->report.loaded = true;
        } else {
          state->report.why_built = std::get<std::string>(graph);
        }
      } catch (const std::exception& e) {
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
  const auto wanted = [](const SnapshotRef& ref) {
    const SpectralSignature* s = ref.spectral();
    return s && has_prefilter_lengths(*s);
  };
  r.added = r.removed = r.replaced = 0;  // this reconcile's (a reload's, after open)
  std::vector<SnapshotRef> refs;
  refs.reserve(data.with_spectral);
  data.for_each([&](const SnapshotRef& ref) {
    if (wanted(ref)) refs.push_back(ref);
  });

  try {
    // Searches may run beside a reconcile after open (Index::follow's
    // reload): changes to the graph take the exclusive lock, a new graph is
    // built without it and swapped in whole.
    bool rebuild = true;
    {
      std::unique_lock lock(state->mutex);
      if (state->graph) {
        // Reconcile: the snapshot (SQLite) is the truth.
        rebuild = false;
        state->reserve(refs.size() > state->graph->cur_element_count ? refs.size() - state->graph->cur_element_count : 0);
        std::array<float, prefilter_dimensions> v;
        for (const SnapshotRef& ref : refs) {
          prefilter_vector_into(*ref.spectral(), state->constants, v);
          switch (state->put(ref.id(), v)) {
            case State::Put::unchanged: break;
            case State::Put::added: ++r.added; break;
            case State::Put::replaced: ++r.replaced; break;
          }
        }
        std::vector<hnswlib::labeltype> gone;
        for (const auto& [label, internal] : state->graph->label_lookup_) {
          if (state->graph->isMarkedDeleted(internal)) continue;
          const auto ref = data.find(static_cast<ModelId>(label));
          if (!ref || !wanted(*ref)) gone.push_back(label);
        }
        for (const auto label : gone) state->erase(static_cast<ModelId>(label));
        r.removed = gone.size();
        // Deleted nodes keep their slots (hnswlib 0.6 cannot reuse them):
        // past a quarter of the graph, build it again.
        if (state->graph->num_deleted_ * 4 > state->graph->cur_element_count) {
          r.why_built = "a quarter of its nodes were deleted";
          rebuild = true;
        }
      }
    }
    if (rebuild) {
      auto fresh = build_graph(state->space, refs, state->constants, options);
      std::unique_lock lock(state->mutex);
      state->graph = std::move(fresh);
      r.built = true;
      r.loaded = false;
      state->dirty = true;
    }
    std::unique_lock lock(state->mutex);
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
  std::array<float, prefilter_dimensions> v;
  if (!prefilter_vector_into(signature, state_->constants, v)) return;
  std::unique_lock lock(state_->mutex);
  state_->put(id, v);
}

void Prefilter::remove(ModelId id) {
  std::unique_lock lock(state_->mutex);
  state_->erase(id);
}

std::vector<ModelId> Prefilter::candidates(const SpectralSignature& query, std::size_t n) const {
  std::array<float, prefilter_dimensions> v;
  std::vector<ModelId> out;
  if (!prefilter_vector_into(query, state_->constants, v) || n == 0) return out;
  std::shared_lock lock(state_->mutex);
  const auto search = [&] {
    auto found = state_->graph->searchKnn(v.data(), n);
    std::vector<ModelId> ids(found.size());
    for (std::size_t i = found.size(); i-- > 0;) {  // the queue pops the farthest first
      ids[i] = static_cast<ModelId>(found.top().second);
      found.pop();
    }
    return ids;
  };
  out = search();
  if (v[affine_flag] != 0.0f) {
    v[affine_flag] = 0.0f;  // prefilter_distance: the canonical blocks alone
    std::vector<ModelId> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    for (const ModelId id : search())
      if (!std::binary_search(sorted.begin(), sorted.end(), id)) out.push_back(id);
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

}  // namespace topomatch::index

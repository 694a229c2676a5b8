#include "collection_graph.hpp"

#include "topomatch/base/run_on_threads.hpp"

#include "checksum.hpp"

#include "topomatch/base/read_file.hpp"
#include "topomatch/base/write_file.hpp"

#include <algorithm>
#include <cstring>
#include <string_view>
#include <mutex>
#include <thread>

namespace topomatch::index {

namespace {

unsigned build_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

/// A fingerprint of what a model's lists were found with: a reindex that
/// changes its signature changes it.
std::uint64_t signature_print(const SpectralSignature& s) {
  Checksum sum;
  for (const auto* v : {&s.log_spectrum, &s.eigenvalues, &s.hks, &s.affine_log_spectrum, &s.affine_eigenvalues,
                        &s.affine_hks, &s.shape}) {
    const auto n = static_cast<std::uint32_t>(v->size());
    sum.add(reinterpret_cast<const char*>(&n), sizeof n);
    sum.add(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(float));
  }
  return sum.value();
}

constexpr char graph_magic[8] = {'T', 'M', 'D', 'I', 'F', 'F', 'G', '1'};

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

/// Reads values from a byte string, refusing to read past its end.
class Reader {
public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof value) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }
  std::size_t at() const noexcept { return at_; }

private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace

CollectionGraph::Pool CollectionGraph::everything(const SnapshotData& data) {
  Pool pool;
  pool.signatures.reserve(data.with_spectral);
  pool.ids.reserve(data.with_spectral);
  data.for_each([&](const SnapshotRef& ref) {
    if (const SpectralSignature* s = ref.spectral()) {
      pool.signatures.push_back(*s);
      pool.ids.push_back(ref.id());
    }
  });
  return pool;
}

CollectionGraph::Pool CollectionGraph::candidates_for(const SnapshotData& data, const SpectralSignature& s,
                                                      const Prefilter& prefilter) {
  Pool pool;
  for (const ModelId id : prefilter.candidates(s, prefilter.options().candidates)) {
    const auto ref = data.find(id);
    if (!ref || !ref->spectral()) continue;
    pool.signatures.push_back(*ref->spectral());
    pool.ids.push_back(id);
  }
  return pool;
}

bool CollectionGraph::exact(const SnapshotData& data, const Prefilter* prefilter) const {
  return !prefilter || data.with_spectral < prefilter->options().min_models;
}

Neighbourhood CollectionGraph::lists_of(const SpectralSignature& s, ModelId id, const Pool& pool,
                                        unsigned threads) const {
  std::vector<std::size_t> self;
  for (std::size_t i = 0; i < pool.ids.size(); ++i)
    if (pool.ids[i] == id) self.push_back(i);
  RankOptions options;
  options.threads = threads;
  Neighbourhood n = spectral_neighbourhood(s, pool.signatures, graph_.options().neighbours, options, self);
  for (auto* list : {&n.spectral, &n.shape}) {
    std::erase_if(*list, [&](GraphEdge& e) {
      const auto it = slot_of_.find(pool.ids[e.node]);
      if (it == slot_of_.end()) return true;
      e.node = it->second;
      return false;
    });
  }
  return n;
}

std::uint32_t CollectionGraph::slot_for(ModelId id) {
  if (const auto it = slot_of_.find(id); it != slot_of_.end()) return it->second;
  std::uint32_t slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(id_of_.size());
    id_of_.push_back(0);
  }
  id_of_[slot] = id;
  if (print_of_.size() < id_of_.size()) print_of_.resize(id_of_.size());
  print_of_[slot] = 0;
  slot_of_.emplace(id, slot);
  return slot;
}

void CollectionGraph::refresh(const SnapshotData& data, std::span<const std::uint32_t> slots, const Prefilter* prefilter,
                              const Pool* all) {
  std::vector<Neighbourhood> lists(slots.size());
  const unsigned threads = slots.size() > 16 ? build_threads() : 1;
  run_on_threads(threads, [&](unsigned t) {
    for (std::size_t i = t; i < slots.size(); i += threads) {
      const ModelId id = id_of_[slots[i]];
      const auto ref = data.find(id);
      if (!ref || !ref->spectral()) continue;
      print_of_[slots[i]] = signature_print(*ref->spectral());
      // Several lists at once each rank on one thread; one list alone may use them all.
      const unsigned rank_threads = threads > 1 ? 1 : 0;
      if (all) {
        lists[i] = lists_of(*ref->spectral(), id, *all, rank_threads);
      } else {
        lists[i] = lists_of(*ref->spectral(), id, candidates_for(data, *ref->spectral(), *prefilter), rank_threads);
      }
    }
  });
  for (std::size_t i = 0; i < slots.size(); ++i) graph_.set(slots[i], std::move(lists[i]));
}

void CollectionGraph::clear_locked() {
  graph_ = DiffusionGraph(graph_.options());
  slot_of_.clear();
  id_of_.clear();
  print_of_.clear();
  free_.clear();
}

void CollectionGraph::build(const SnapshotData& data, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
  clear_locked();
  std::vector<std::uint32_t> slots;
  data.for_each([&](const SnapshotRef& ref) {
    if (ref.spectral()) slots.push_back(slot_for(ref.id()));
  });
  graph_.begin_batch();
  if (exact(data, prefilter)) {
    const Pool all = everything(data);
    refresh(data, slots, prefilter, &all);
  } else {
    refresh(data, slots, prefilter, nullptr);
  }
  graph_.end_batch();
}

void CollectionGraph::add(const SnapshotData& data, std::span<const ModelId> ids, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
  add_locked(data, ids, prefilter);
}

void CollectionGraph::add_locked(const SnapshotData& data, std::span<const ModelId> ids, const Prefilter* prefilter) {
  std::vector<std::uint32_t> added;
  for (const ModelId id : ids) {
    const auto ref = data.find(id);
    if (ref && ref->spectral()) added.push_back(slot_for(id));
  }
  if (added.empty()) return;
  std::optional<Pool> all;
  if (exact(data, prefilter)) all = everything(data);
  refresh(data, added, prefilter, all ? &*all : nullptr);
  // The models the new ones name are the likeliest to name them in turn.
  std::vector<std::uint32_t> near;
  for (const std::uint32_t slot : added) {
    const Neighbourhood& n = graph_.neighbourhood(slot);
    for (const auto* list : {&n.spectral, &n.shape})
      for (const GraphEdge& e : *list) near.push_back(e.node);
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  std::erase_if(near, [&](std::uint32_t s) { return std::find(added.begin(), added.end(), s) != added.end(); });
  refresh(data, near, prefilter, all ? &*all : nullptr);
}

void CollectionGraph::remove(const SnapshotData& data, ModelId id, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
  remove_locked(data, id, prefilter);
}

void CollectionGraph::remove_locked(const SnapshotData& data, ModelId id, const Prefilter* prefilter) {
  const auto it = slot_of_.find(id);
  if (it == slot_of_.end()) return;
  const std::uint32_t slot = it->second;
  std::vector<std::uint32_t> named(graph_.pointing_to(slot));
  graph_.clear(slot);
  slot_of_.erase(it);
  id_of_[slot] = 0;
  free_.push_back(slot);
  std::erase_if(named, [&](std::uint32_t s) { return !graph_.used(s); });
  std::optional<Pool> all;
  if (exact(data, prefilter)) all = everything(data);
  refresh(data, named, prefilter, all ? &*all : nullptr);
}

std::vector<SnapshotHit> CollectionGraph::search(const SnapshotData& data, const SpectralCollection& pool,
                                                 std::span<const ModelId> pool_ids, const SpectralSignature& query,
                                                 const RankOptions& options, ModelId self) const {
  const std::shared_lock lock(mutex_);
  const auto slot_of = [&](ModelId id) {
    const auto it = slot_of_.find(id);
    return it == slot_of_.end() ? UINT32_MAX : it->second;
  };
  const auto ref_of = [&](std::uint32_t slot) -> std::optional<SnapshotRef> {
    if (slot >= id_of_.size() || id_of_[slot] == 0) return std::nullopt;
    return data.find(id_of_[slot]);
  };
  const SpectralGraphView view{
      &graph_, [&](std::size_t position) { return slot_of(pool_ids[position]); },
      [&](std::uint32_t slot) -> const SpectralSignature* {
        const auto ref = ref_of(slot);
        return ref ? ref->spectral() : nullptr;
      }};
  std::vector<std::size_t> exclude;
  if (self != 0)
    for (std::size_t i = 0; i < pool_ids.size(); ++i)
      if (pool_ids[i] == self) exclude.push_back(i);
  std::vector<SnapshotHit> hits;
  for (const RankedHit& h : rank_spectral_diffused(query, pool, view, options, exclude, self ? slot_of(self) : UINT32_MAX)) {
    const auto ref = ref_of(static_cast<std::uint32_t>(h.index));
    if (!ref) continue;
    SnapshotHit hit{ref->id(), ref->name(), ref->label(), h.score, h.terms, h.direct, h.affine};
    for (const std::size_t v : h.via)
      if (const auto via = ref_of(static_cast<std::uint32_t>(v))) hit.via.push_back({via->id(), via->name()});
    hit.diffused = h.diffused;
    hits.push_back(std::move(hit));
  }
  return hits;
}

CollectionGraph::Report CollectionGraph::reconcile(const SnapshotData& data, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
  Report r;
  std::vector<ModelId> gone;
  for (const auto& [id, slot] : slot_of_) {
    const auto ref = data.find(id);
    if (!ref || !ref->spectral()) gone.push_back(id);
  }
  std::sort(gone.begin(), gone.end());
  for (const ModelId id : gone) remove_locked(data, id, prefilter);
  r.removed = gone.size();
  std::vector<ModelId> fresh, changed;
  data.for_each([&](const SnapshotRef& ref) {
    const SpectralSignature* s = ref.spectral();
    if (!s) return;
    const auto it = slot_of_.find(ref.id());
    if (it == slot_of_.end()) {
      fresh.push_back(ref.id());
    } else if (print_of_[it->second] != signature_print(*s) || !graph_.used(it->second)) {
      changed.push_back(ref.id());
    }
  });
  r.added = fresh.size();
  r.refreshed = changed.size();
  fresh.insert(fresh.end(), changed.begin(), changed.end());
  if (!fresh.empty()) add_locked(data, fresh, prefilter);
  return r;
}

Expected<void> CollectionGraph::save(const std::filesystem::path& file) const {
  std::string out;
  {
    const std::shared_lock lock(mutex_);
    const DiffusionOptions& o = graph_.options();
    out.append(graph_magic, sizeof graph_magic);
    put(out, std::uint32_t{1});
    put(out, static_cast<std::uint32_t>(o.neighbours));
    put(out, static_cast<std::uint32_t>(o.scale_rank));
    put(out, o.shape_weight);
    put(out, static_cast<std::uint64_t>(slot_of_.size()));
    out.reserve(out.size() + slot_of_.size() * (40 + 2 * o.neighbours * 12));
    for (std::uint32_t slot = 0; slot < id_of_.size(); ++slot) {
      if (id_of_[slot] == 0) continue;
      put(out, static_cast<std::uint64_t>(id_of_[slot]));
      put(out, print_of_[slot]);
      const bool used = graph_.used(slot);
      const Neighbourhood empty;
      const Neighbourhood& n = used ? graph_.neighbourhood(slot) : empty;
      put(out, n.openness);
      put(out, static_cast<std::uint8_t>(n.spectral.size()));
      put(out, static_cast<std::uint8_t>(n.shape.size()));
      for (const auto* list : {&n.spectral, &n.shape})
        for (const GraphEdge& e : *list) {
          put(out, static_cast<std::uint64_t>(id_of_[e.node]));
          put(out, e.distance);
        }
    }
  }
  Checksum sum;
  sum.add(out.data(), out.size());
  put(out, sum.value());
  return write_file(file, out);
}

CollectionGraph::Report CollectionGraph::load(const std::filesystem::path& file, const SnapshotData& data,
                                              const Prefilter* prefilter) {
  Report r;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    r.why_not = "no graph file yet";
    return r;
  }
  auto bytes = read_file(file);
  if (!bytes) {
    r.why_not = bytes.error().message;
    return r;
  }
  const auto damaged = [&](std::string why) {
    const std::unique_lock lock(mutex_);
    clear_locked();
    r = Report{};
    r.why_not = std::move(why);
    return r;
  };
  if (bytes->size() < sizeof graph_magic + sizeof(std::uint64_t)) return damaged("the graph file is truncated");
  const std::string_view body(bytes->data(), bytes->size() - sizeof(std::uint64_t));
  std::uint64_t stored_sum;
  std::memcpy(&stored_sum, bytes->data() + body.size(), sizeof stored_sum);
  Checksum sum;
  sum.add(body.data(), body.size());
  if (sum.value() != stored_sum) return damaged("the graph file's checksum does not match");
  if (std::memcmp(body.data(), graph_magic, sizeof graph_magic) != 0) return damaged("not a diffusion graph file");
  Reader in(body.substr(sizeof graph_magic));
  std::uint32_t version = 0, k = 0, scale_rank = 0;
  double shape_weight = 0.0;
  std::uint64_t nodes = 0;
  if (!in.get(version) || !in.get(k) || !in.get(scale_rank) || !in.get(shape_weight) || !in.get(nodes))
    return damaged("the graph file's header is truncated");
  const DiffusionOptions& o = graph_.options();
  if (version != 1 || k != o.neighbours || scale_rank != o.scale_rank || shape_weight != o.shape_weight)
    return damaged("the graph file was made with other options");
  struct Record {
    ModelId id;
    std::uint64_t print;
    double openness;
    std::vector<std::pair<ModelId, float>> spectral, shape;
  };
  std::vector<Record> records;
  records.reserve(std::min<std::uint64_t>(nodes, body.size() / 26));
  for (std::uint64_t i = 0; i < nodes; ++i) {
    Record rec{};
    std::uint64_t id = 0;
    std::uint8_t ns = 0, nh = 0;
    if (!in.get(id) || !in.get(rec.print) || !in.get(rec.openness) || !in.get(ns) || !in.get(nh))
      return damaged("the graph file is truncated");
    rec.id = static_cast<ModelId>(id);
    for (auto [list, count] : {std::pair{&rec.spectral, ns}, std::pair{&rec.shape, nh}})
      for (std::uint8_t e = 0; e < count; ++e) {
        std::uint64_t to = 0;
        float d = 0.0f;
        if (!in.get(to) || !in.get(d)) return damaged("the graph file is truncated");
        list->emplace_back(static_cast<ModelId>(to), d);
      }
    if (rec.id == 0) return damaged("the graph file names model 0");
    records.push_back(std::move(rec));
  }
  {
    const std::unique_lock lock(mutex_);
    clear_locked();
    for (const Record& rec : records) slot_for(rec.id);
    graph_.begin_batch();
    for (const Record& rec : records) {
      Neighbourhood n;
      n.openness = rec.openness;
      for (auto [from, to] : {std::pair{&rec.spectral, &n.spectral}, std::pair{&rec.shape, &n.shape}})
        for (const auto& [id, d] : *from)
          if (const auto it = slot_of_.find(id); it != slot_of_.end()) to->push_back({it->second, d});
      const std::uint32_t slot = slot_of_.at(rec.id);
      graph_.set(slot, std::move(n));
      print_of_[slot] = rec.print;
    }
    graph_.end_batch();
  }
  r = reconcile(data, prefilter);
  r.loaded = true;
  return r;
}

std::size_t CollectionGraph::size() const {
  const std::shared_lock lock(mutex_);
  return slot_of_.size();
}

std::size_t CollectionGraph::memory_bytes() const {
  const std::shared_lock lock(mutex_);
  return graph_.memory_bytes() + id_of_.capacity() * sizeof(ModelId) + slot_of_.size() * 32;
}

}  // namespace topomatch::index

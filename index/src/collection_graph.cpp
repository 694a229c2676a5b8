#include "collection_graph.hpp"

#include "topomatch/base/run_on_threads.hpp"

#include <algorithm>
#include <mutex>
#include <thread>

namespace topomatch::index {

namespace {

unsigned build_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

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

Neighbourhood CollectionGraph::lists_of(const SpectralSignature& s, ModelId id, const Pool& pool) const {
  std::vector<std::size_t> self;
  for (std::size_t i = 0; i < pool.ids.size(); ++i)
    if (pool.ids[i] == id) self.push_back(i);
  Neighbourhood n = spectral_neighbourhood(s, pool.signatures, graph_.options().neighbours, RankOptions{}, self);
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
      if (all) {
        lists[i] = lists_of(*ref->spectral(), id, *all);
      } else {
        lists[i] = lists_of(*ref->spectral(), id, candidates_for(data, *ref->spectral(), *prefilter));
      }
    }
  });
  for (std::size_t i = 0; i < slots.size(); ++i) graph_.set(slots[i], std::move(lists[i]));
}

void CollectionGraph::build(const SnapshotData& data, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
  graph_ = DiffusionGraph(graph_.options());
  slot_of_.clear();
  id_of_.clear();
  free_.clear();
  std::vector<std::uint32_t> slots;
  data.for_each([&](const SnapshotRef& ref) {
    if (ref.spectral()) slots.push_back(slot_for(ref.id()));
  });
  if (exact(data, prefilter)) {
    const Pool all = everything(data);
    refresh(data, slots, prefilter, &all);
  } else {
    refresh(data, slots, prefilter, nullptr);
  }
}

void CollectionGraph::add(const SnapshotData& data, std::span<const ModelId> ids, const Prefilter* prefilter) {
  const std::unique_lock lock(mutex_);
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

std::size_t CollectionGraph::size() const {
  const std::shared_lock lock(mutex_);
  return slot_of_.size();
}

std::size_t CollectionGraph::memory_bytes() const {
  const std::shared_lock lock(mutex_);
  return graph_.memory_bytes() + id_of_.capacity() * sizeof(ModelId) + slot_of_.size() * 32;
}

}  // namespace topomatch::index

// The copy-on-write ranking snapshot of snapshot.hpp. Ranking itself is
// core's rank functions; this file keeps the collection and maps result
// positions back to model ids.
#include "topomatch/index/snapshot.hpp"

#include "topomatch/model/analysis.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/storage/blob.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <thread>
#include <utility>

namespace topomatch::index {
namespace {

std::size_t string_bytes(const std::string& s) noexcept {
  // Short strings live inside the object (SSO); longer ones own a heap block.
  return s.capacity() > 15 ? s.capacity() + 1 : 0;
}

std::size_t signature_heap_bytes(const Signature& s) noexcept { return s.memory_bytes() - sizeof(Signature); }

/// A segment as one entry per model, and back: a change rebuilds the
/// segments it touches from this form.
std::vector<SnapshotEntry> entries_of(const SnapshotSegment& seg) {
  std::vector<SnapshotEntry> out(seg.size());
  for (std::size_t row = 0; row < seg.size(); ++row) {
    out[row].id = seg.ids[row];
    out[row].name = seg.names[row];
    out[row].label = seg.labels[row];
    out[row].signature = seg.signatures[row];
  }
  for (std::size_t i = 0; i < seg.d2.rows.size(); ++i) out[seg.d2.rows[i]].d2 = seg.d2.values[i];
  for (std::size_t i = 0; i < seg.spectral.rows.size(); ++i) out[seg.spectral.rows[i]].spectral = seg.spectral.values[i];
  for (std::size_t i = 0; i < seg.shapedna.rows.size(); ++i) out[seg.shapedna.rows[i]].shapedna = seg.shapedna.values[i];
  return out;
}

template <class T>
void append(SnapshotColumn<T>& column, std::optional<T>&& value, std::size_t row) {
  if (!value) return;
  column.values.push_back(std::move(*value));
  column.rows.push_back(static_cast<std::uint32_t>(row));
}

/// entries[begin, end), sorted by id, as one segment.
std::shared_ptr<const SnapshotSegment> segment_of(std::vector<SnapshotEntry>& entries, std::size_t begin, std::size_t end) {
  auto seg = std::make_shared<SnapshotSegment>();
  const std::size_t n = end - begin;
  seg->ids.reserve(n);
  seg->names.reserve(n);
  seg->labels.reserve(n);
  seg->signatures.reserve(n);
  for (std::size_t row = 0; row < n; ++row) {
    SnapshotEntry& e = entries[begin + row];
    seg->ids.push_back(e.id);
    seg->names.push_back(std::move(e.name));
    seg->labels.push_back(std::move(e.label));
    seg->signatures.push_back(std::move(e.signature));
    append(seg->d2, std::move(e.d2), row);
    append(seg->spectral, std::move(e.spectral), row);
    append(seg->shapedna, std::move(e.shapedna), row);
  }
  return seg;
}

/// Sorted entries as full segments (the last one possibly short), appended to `out`.
void append_segments(std::vector<SnapshotEntry>& entries, std::vector<std::shared_ptr<const SnapshotSegment>>& out) {
  for (std::size_t begin = 0; begin < entries.size(); begin += snapshot_segment_models)
    out.push_back(segment_of(entries, begin, std::min(entries.size(), begin + snapshot_segment_models)));
}

std::shared_ptr<SnapshotData> data_of(std::vector<std::shared_ptr<const SnapshotSegment>> segments,
                                      std::vector<ModelId> corrupt) {
  auto data = std::make_shared<SnapshotData>();
  for (const auto& seg : segments) {
    data->models += seg->size();
    data->with_d2 += seg->d2.values.size();
    data->with_spectral += seg->spectral.values.size();
    data->with_shapedna += seg->shapedna.values.size();
  }
  data->segments = std::move(segments);
  data->corrupt = std::move(corrupt);
  return data;
}

/// Index of the segment that holds, or would hold, `id`: the last one whose
/// first id is not above it (the first segment for smaller ids).
std::size_t segment_for(const SnapshotData& data, ModelId id) {
  const auto it = std::upper_bound(data.segments.begin(), data.segments.end(), id,
                                   [](ModelId x, const auto& seg) { return x < seg->ids.front(); });
  return it == data.segments.begin() ? 0 : static_cast<std::size_t>(it - data.segments.begin()) - 1;
}

SnapshotHit hit_of(const SnapshotSegment& seg, std::size_t row, const RankedHit& h) {
  return SnapshotHit{seg.ids[row], seg.names[row], seg.labels[row], h.score, h.terms, h.direct, h.affine};
}

/// The best k of hits gathered segment by segment (k = 0: all).
std::vector<SnapshotHit> best_of(std::vector<SnapshotHit> hits, std::size_t k) {
  if (k != 0 && hits.size() > k) {
    std::partial_sort(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(k), hits.end(), better_hit);
    hits.resize(k);
  } else {
    std::sort(hits.begin(), hits.end(), better_hit);
  }
  return hits;
}

/// rank() needs equal dimensions. A database caught half-way through a
/// reindex to other bands (or D2 bins) holds both: rank against the rows that
/// match the query, on a filtered copy, rather than read past a shorter vector.
template <class T, class Size, class Rank>
void rank_matching(const SnapshotSegment& seg, std::span<const T> values, std::span<const std::uint32_t> rows,
                   const T& query, Size size, Rank rank_fn, const RankOptions& options, std::vector<SnapshotHit>& hits) {
  const auto wanted = size(query);
  if (std::all_of(values.begin(), values.end(), [&](const T& v) { return size(v) == wanted; })) {
    for (const RankedHit& h : rank_fn(query, values, options)) hits.push_back(hit_of(seg, rows[h.index], h));
    return;
  }
  std::vector<T> same;
  std::vector<std::uint32_t> same_rows;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (size(values[i]) != wanted) continue;
    same.push_back(values[i]);
    same_rows.push_back(rows[i]);
  }
  for (const RankedHit& h : rank_fn(query, std::span<const T>(same), options)) hits.push_back(hit_of(seg, same_rows[h.index], h));
}

/// Index rows copied out of SQLite, to be decoded on another thread: every
/// field's bytes in one buffer.
struct RawField {
  std::size_t offset = 0, size = 0;
  bool present = false;
};
struct RawRow {
  ModelId id = 0;
  RawField name, label, signature, d2, spectral, shapedna;
};
struct RawRows {
  std::string bytes;
  std::vector<RawRow> rows;

  void add(const IndexRow& r) {
    const auto keep = [this](std::optional<std::string_view> v) {
      RawField f;
      if (!v) return f;
      f = {bytes.size(), v->size(), true};
      bytes.append(*v);
      return f;
    };
    if (rows.empty()) {
      bytes.reserve(snapshot_segment_models * 2560);
      rows.reserve(snapshot_segment_models);
    }
    rows.push_back({r.id, keep(r.name), keep(r.label), keep(r.signature_blob), keep(r.d2_blob), keep(r.spectral_blob),
                    keep(r.shapedna_blob)});
  }
  IndexRow view(const RawRow& raw) const {
    const auto field = [this](const RawField& f) -> std::optional<std::string_view> {
      if (!f.present) return std::nullopt;
      return std::string_view(bytes).substr(f.offset, f.size);
    };
    IndexRow r;
    r.id = raw.id;
    r.name = *field(raw.name);
    r.label = field(raw.label);
    r.signature_blob = *field(raw.signature);
    r.d2_blob = field(raw.d2);
    r.spectral_blob = field(raw.spectral);
    r.shapedna_blob = field(raw.shapedna);
    return r;
  }
};

std::string need_reindex(Method method, std::size_t missing, std::size_t total) {
  return std::to_string(missing) + " of " + std::to_string(total) + " stored models have no " +
         std::string(to_string(method)) +
         " descriptor of this build's kind (stored by an older topomatch or with other options): run "
         "`topomatch reindex`, or search with another method";
}

}  // namespace

template <class T>
const T* SnapshotColumn<T>::of_row(std::size_t row) const noexcept {
  const auto it = std::lower_bound(rows.begin(), rows.end(), static_cast<std::uint32_t>(row));
  if (it == rows.end() || *it != row) return nullptr;
  return &values[static_cast<std::size_t>(it - rows.begin())];
}
template struct SnapshotColumn<D2Descriptor>;
template struct SnapshotColumn<SpectralSignature>;
template struct SnapshotColumn<ShapeDnaDescriptor>;

QueryDescriptors query_descriptors(const Analysis& a) {
  QueryDescriptors q;
  q.paper = signature(a.topo);
  if (a.spectral) q.spectral = spectral_signature(*a.spectral, a.topo);
  q.shapedna = a.shapedna;
  q.d2 = a.d2;
  return q;
}

SnapshotEntry snapshot_entry(ModelId id, const NewModel& model) {
  SnapshotEntry e{id, model.name, model.label, signature(model.topo), model.d2, std::nullopt, model.shapedna};
  if (model.spectral) e.spectral = spectral_signature(*model.spectral, model.topo);
  return e;
}

bool better_hit(const SnapshotHit& a, const SnapshotHit& b) noexcept {
  return a.score > b.score || (a.score == b.score && a.id < b.id);
}

std::optional<SnapshotEntry> snapshot_entry_of(const IndexRow& r) {
  auto sig = storage::decode_signature(r.signature_blob);
  SnapshotEntry e;
  bool ok = sig.has_value();
  const auto decode_into = [&ok](auto& slot, const std::optional<std::string_view>& blob, auto decode) {
    if (!ok || !blob) return;
    auto decoded = decode(*blob);
    ok = decoded.has_value();
    if (ok) slot = std::move(*decoded);
  };
  decode_into(e.d2, r.d2_blob, [](std::string_view b) { return storage::decode_d2(b); });
  decode_into(e.spectral, r.spectral_blob, [](std::string_view b) { return storage::decode_spectral_signature(b); });
  // An older format is not compared with this build's: the model counts as
  // without a spectral descriptor (the spectral method asks for reindex).
  if (e.spectral && e.spectral->format_version != SpectralDescriptor::current_format_version) e.spectral.reset();
  decode_into(e.shapedna, r.shapedna_blob, [](std::string_view b) { return storage::decode_shapedna(b); });
  if (!ok) return std::nullopt;
  e.id = r.id;
  e.name = std::string(r.name);
  if (r.label) e.label = std::string(*r.label);
  e.signature = std::move(*sig);
  return e;
}

std::optional<std::size_t> SnapshotSegment::row(ModelId id) const noexcept {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it == ids.end() || *it != id) return std::nullopt;
  return static_cast<std::size_t>(it - ids.begin());
}

std::size_t SnapshotSegment::memory_bytes() const noexcept {
  std::size_t bytes = sizeof(SnapshotSegment);
  bytes += ids.capacity() * sizeof(ModelId);
  bytes += names.capacity() * sizeof(std::string);
  for (const auto& n : names) bytes += string_bytes(n);
  bytes += labels.capacity() * sizeof(std::optional<std::string>);
  for (const auto& l : labels) bytes += l ? string_bytes(*l) : 0;
  bytes += signatures.capacity() * sizeof(Signature);
  for (const auto& s : signatures) bytes += signature_heap_bytes(s);
  bytes += d2.values.capacity() * sizeof(D2Descriptor) + d2.rows.capacity() * sizeof(std::uint32_t);
  for (const auto& h : d2.values) bytes += h.histogram.capacity() * sizeof(float);
  bytes += spectral.values.capacity() * sizeof(SpectralSignature) + spectral.rows.capacity() * sizeof(std::uint32_t);
  for (const auto& s : spectral.values) bytes += s.memory_bytes() - sizeof(SpectralSignature);
  bytes += shapedna.values.capacity() * sizeof(ShapeDnaDescriptor) + shapedna.rows.capacity() * sizeof(std::uint32_t);
  for (const auto& s : shapedna.values) bytes += s.eigenvalues.capacity() * sizeof(float);
  return bytes;
}

std::optional<SnapshotRef> SnapshotData::find(ModelId id) const noexcept {
  if (segments.empty()) return std::nullopt;
  const SnapshotSegment& seg = *segments[segment_for(*this, id)];
  const auto row = seg.row(id);
  if (!row) return std::nullopt;
  return SnapshotRef{&seg, *row};
}

std::vector<ModelId> SnapshotData::ids() const {
  std::vector<ModelId> out;
  out.reserve(models);
  for (const auto& seg : segments) out.insert(out.end(), seg->ids.begin(), seg->ids.end());
  return out;
}

std::size_t SnapshotData::missing(Method method) const noexcept {
  switch (method) {
    case Method::paper: return 0;
    case Method::d2: return size() - with_d2;
    case Method::spectral: return size() - with_spectral;
    case Method::shapedna: return size() - with_shapedna;
  }
  return 0;
}

std::size_t SnapshotData::memory_bytes() const noexcept {
  std::size_t bytes = sizeof(SnapshotData) + segments.capacity() * sizeof(segments[0]);
  for (const auto& seg : segments) bytes += seg->memory_bytes();
  bytes += corrupt.capacity() * sizeof(ModelId);
  return bytes;
}

Snapshot::Snapshot() : data_(std::make_shared<const SnapshotData>()) {}
Snapshot::~Snapshot() = default;

Snapshot::Snapshot(Snapshot&& other) noexcept : data_(other.data()) {}

Snapshot& Snapshot::operator=(Snapshot&& other) noexcept {
  if (this != &other) {
    auto incoming = other.data();
    std::lock_guard write(write_mutex_);
    std::lock_guard read(read_mutex_);
    data_ = std::move(incoming);
  }
  return *this;
}

namespace {

/// One batch of rows decoded: its segment (none when every row failed),
/// the ids that failed validation, and whether the ids came ascending.
struct DecodedBatch {
  std::shared_ptr<const SnapshotSegment> segment;
  std::vector<ModelId> corrupt;
  bool ordered = true;
};

DecodedBatch decoded_batch(const RawRows& rows) {
  DecodedBatch out;
  std::vector<SnapshotEntry> entries;
  entries.reserve(rows.rows.size());
  ModelId last = 0;
  for (const RawRow& raw : rows.rows) {
    auto e = snapshot_entry_of(rows.view(raw));
    if (!e) {
      out.corrupt.push_back(raw.id);
      continue;
    }
    out.ordered = out.ordered && e->id > last;
    last = e->id;
    entries.push_back(std::move(*e));
  }
  if (!entries.empty()) out.segment = segment_of(entries, 0, entries.size());
  return out;
}

/// Decoder threads fed batches of rows by one producer (the scan), at most
/// two per thread in flight, which bounds the rows held; the results come
/// back in batch order. Whatever happens, the threads stop and are joined
/// when it is destroyed.
class BatchDecoder {
public:
  explicit BatchDecoder(unsigned threads) : limit_(2 * threads) {
    for (unsigned t = 0; t < threads; ++t) pool_.emplace_back([this] { run(); });
  }
  ~BatchDecoder() { stop(); }
  BatchDecoder(const BatchDecoder&) = delete;
  BatchDecoder& operator=(const BatchDecoder&) = delete;

  void add(RawRows rows) {
    std::unique_lock lock(mutex_);
    wake_scan_.wait(lock, [&] { return queue_.size() < limit_; });
    decoded_.emplace_back();
    queue_.emplace_back(batches_++, std::move(rows));
    lock.unlock();
    wake_decoder_.notify_one();
  }

  /// Every batch decoded, in the order added; rethrows the first failure of
  /// a decoder thread.
  std::deque<DecodedBatch> finish() {
    stop();
    if (failure_) std::rethrow_exception(failure_);
    return std::move(decoded_);
  }

private:
  void run() {
    for (;;) {
      std::pair<std::size_t, RawRows> job;
      {
        std::unique_lock lock(mutex_);
        wake_decoder_.wait(lock, [&] { return !queue_.empty() || scanned_; });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      wake_scan_.notify_one();
      DecodedBatch out;
      try {
        out = decoded_batch(job.second);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      decoded_[job.first] = std::move(out);
    }
  }

  void stop() {
    {
      std::lock_guard lock(mutex_);
      scanned_ = true;
    }
    wake_decoder_.notify_all();
    pool_.clear();  // joins
  }

  std::size_t limit_;
  std::mutex mutex_;
  std::condition_variable wake_decoder_, wake_scan_;
  std::deque<std::pair<std::size_t, RawRows>> queue_;  ///< batch number, rows
  std::deque<DecodedBatch> decoded_;                  ///< by batch number; elements never move
  std::size_t batches_ = 0;
  bool scanned_ = false;
  std::exception_ptr failure_;
  std::vector<std::jthread> pool_;  ///< last: joined before the rest is destroyed
};

}  // namespace

Expected<Snapshot> Snapshot::load(Store& store) {
  // Rows come in id order. The scan copies one segment's worth of rows at a
  // time out of SQLite (a memcpy each) and hands the batch to decoder
  // threads, which build its segment: decoding and its allocations are most
  // of a load, and SQLite's part is a small one.
  std::deque<DecodedBatch> decoded;
  {
    BatchDecoder decoder(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
    RawRows pending;
    auto rows = store.scan_index([&](const IndexRow& r) {
      pending.add(r);
      if (pending.rows.size() == snapshot_segment_models) decoder.add(std::exchange(pending, RawRows{}));
    });
    if (rows && !pending.rows.empty()) decoder.add(std::move(pending));
    decoded = decoder.finish();
    if (!rows) return std::unexpected(rows.error());
  }

  std::vector<std::shared_ptr<const SnapshotSegment>> segments;
  std::vector<ModelId> corrupt;
  bool ordered = true;
  for (DecodedBatch& d : decoded) {
    ordered = ordered && d.ordered;
    if (d.segment) {
      ordered = ordered && (segments.empty() || segments.back()->ids.back() < d.segment->ids.front());
      segments.push_back(std::move(d.segment));
    }
    corrupt.insert(corrupt.end(), d.corrupt.begin(), d.corrupt.end());
  }
  Snapshot s;
  s.data_ = data_of(std::move(segments), std::move(corrupt));
  if (!ordered) {  // scan_index promises id order; never rank on a broken promise
    std::vector<SnapshotEntry> all;
    for (const auto& seg : s.data_->segments) {
      auto part = entries_of(*seg);
      std::move(part.begin(), part.end(), std::back_inserter(all));
    }
    Snapshot sorted;
    sorted.insert(std::move(all));
    sorted.data_ = data_of(sorted.data_->segments, s.data_->corrupt);
    return sorted;
  }
  return s;
}

std::shared_ptr<const SnapshotData> Snapshot::data() const {
  std::lock_guard lock(read_mutex_);
  return data_;
}

std::size_t Snapshot::size() const { return data()->size(); }

void Snapshot::insert(SnapshotEntry entry) {
  std::vector<SnapshotEntry> one;
  one.push_back(std::move(entry));
  insert(std::move(one));
}

void Snapshot::insert(std::vector<SnapshotEntry> entries) {
  if (entries.empty()) return;
  std::lock_guard write(write_mutex_);
  const auto old = data();
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  // A later entry for the same id wins.
  std::vector<SnapshotEntry> unique;
  for (auto& e : entries) {
    if (!unique.empty() && unique.back().id == e.id) unique.back() = std::move(e);
    else unique.push_back(std::move(e));
  }
  std::vector<ModelId> unique_ids;
  unique_ids.reserve(unique.size());
  for (const auto& e : unique) unique_ids.push_back(e.id);
  // Each entry goes to the segment that covers its id; each touched segment
  // is rebuilt with its new entries merged in (an equal id replaces the old
  // row) and split when it outgrows the segment size. The others are shared.
  std::vector<std::shared_ptr<const SnapshotSegment>> segments;
  segments.reserve(old->segments.size() + unique.size() / snapshot_segment_models + 1);
  std::size_t next = 0;  // first of `unique` not yet placed
  for (std::size_t si = 0; si < old->segments.size(); ++si) {
    const SnapshotSegment& seg = *old->segments[si];
    const bool last = si + 1 == old->segments.size();
    const ModelId next_first = last ? 0 : old->segments[si + 1]->ids.front();
    std::size_t end = next;
    while (end < unique.size() && (last || unique[end].id < next_first)) ++end;
    if (end == next) {
      segments.push_back(old->segments[si]);
      continue;
    }
    std::vector<SnapshotEntry> current = entries_of(seg);
    std::vector<SnapshotEntry> merged;
    merged.reserve(current.size() + (end - next));
    std::size_t i = 0, j = next;
    while (i < current.size() || j < end) {
      const bool take_new = j < end && (i == current.size() || unique[j].id <= current[i].id);
      if (take_new) {
        if (i < current.size() && unique[j].id == current[i].id) ++i;
        merged.push_back(std::move(unique[j++]));
      } else {
        merged.push_back(std::move(current[i++]));
      }
    }
    append_segments(merged, segments);
    next = end;
  }
  if (next < unique.size()) {  // an empty snapshot
    std::vector<SnapshotEntry> rest(std::make_move_iterator(unique.begin() + static_cast<std::ptrdiff_t>(next)),
                                    std::make_move_iterator(unique.end()));
    append_segments(rest, segments);
  }
  // A model put again after a corrupt load is healthy now.
  std::vector<ModelId> corrupt = old->corrupt;
  std::erase_if(corrupt, [&](ModelId id) {
    return std::binary_search(unique_ids.begin(), unique_ids.end(), id);
  });
  auto data = data_of(std::move(segments), std::move(corrupt));
  std::lock_guard read(read_mutex_);
  data_ = std::move(data);
}

bool Snapshot::erase(ModelId id) {
  std::lock_guard write(write_mutex_);
  const auto old = data();
  const bool was_corrupt = std::find(old->corrupt.begin(), old->corrupt.end(), id) != old->corrupt.end();
  const auto ref = old->find(id);
  if (!ref && !was_corrupt) return false;
  std::vector<std::shared_ptr<const SnapshotSegment>> segments = old->segments;
  if (ref) {
    const std::size_t si = segment_for(*old, id);
    std::vector<SnapshotEntry> entries = entries_of(*segments[si]);
    entries.erase(entries.begin() + static_cast<std::ptrdiff_t>(ref->row));
    if (entries.empty()) segments.erase(segments.begin() + static_cast<std::ptrdiff_t>(si));
    else segments[si] = segment_of(entries, 0, entries.size());
  }
  std::vector<ModelId> corrupt = old->corrupt;
  std::erase(corrupt, id);
  auto data = data_of(std::move(segments), std::move(corrupt));
  std::lock_guard read(read_mutex_);
  data_ = std::move(data);
  return ref.has_value();
}

Expected<void> spectral_searchable(const SnapshotData& data, const SpectralSignature& query) {
  const std::size_t eigenvalues = query.log_spectrum.size();
  std::size_t other = 0;
  for (const auto& seg : data.segments)
    other += static_cast<std::size_t>(std::count_if(seg->spectral.values.begin(), seg->spectral.values.end(),
                                                    [&](const SpectralSignature& s) {
                                                      return s.log_spectrum.size() != eigenvalues;
                                                    }));
  if (data.missing(Method::spectral) + other > 0)
    return make_error(ErrorCode::conflict,
                      need_reindex(Method::spectral, data.missing(Method::spectral) + other, data.size()));
  return {};
}

Expected<std::vector<SnapshotHit>> Snapshot::search(const QueryDescriptors& query, const SearchOptions& options) const {
  const auto data = this->data();
  const Method method = options.method;
  const auto lacks = [&] {
    return make_error(ErrorCode::bad_parameter,
                      "the query has no " + std::string(to_string(method)) + " descriptor to search with");
  };
  // Each segment gives its own best k; the best k of those are the answer.
  std::vector<SnapshotHit> hits;
  const RankOptions& rank_options = options.rank;
  switch (method) {
    case Method::d2: {
      if (!query.d2) return lacks();
      for (const auto& seg : data->segments)
        rank_matching<D2Descriptor>(
            *seg, seg->d2.values, seg->d2.rows, *query.d2, [](const D2Descriptor& d) { return d.histogram.size(); },
            [](const D2Descriptor& q, std::span<const D2Descriptor> c, const RankOptions& o) { return rank_d2(q, c, o); },
            rank_options, hits);
      return best_of(std::move(hits), rank_options.k);
    }
    case Method::spectral: {
      if (!query.spectral) return lacks();
      if (auto ok = spectral_searchable(*data, *query.spectral); !ok) return std::unexpected(ok.error());
      // One ranking over every segment, so that the expansion's neighbour is
      // the nearest of the whole collection.
      // A hit's segment is found from where each segment starts in it.
      SpectralCollection collection;
      std::vector<std::size_t> starts;
      collection.reserve(data->with_spectral);
      starts.reserve(data->segments.size());
      for (const auto& seg : data->segments) {
        starts.push_back(collection.size());
        collection.append(seg->spectral.values);
      }
      for (const RankedHit& h : rank_spectral(*query.spectral, collection, rank_options)) {
        const auto s = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), h.index) - starts.begin()) - 1;
        const SnapshotSegment& seg = *data->segments[s];
        hits.push_back(hit_of(seg, seg.spectral.rows[h.index - starts[s]], h));
      }
      return best_of(std::move(hits), rank_options.k);
    }
    case Method::shapedna: {
      if (!query.shapedna) return lacks();
      if (data->missing(method) > 0)
        return make_error(ErrorCode::conflict, need_reindex(method, data->missing(method), data->size()));
      for (const auto& seg : data->segments)
        for (const RankedHit& h : rank_shapedna(*query.shapedna, seg->shapedna.values, rank_options))
          hits.push_back(hit_of(*seg, seg->shapedna.rows[h.index], h));
      return best_of(std::move(hits), rank_options.k);
    }
    case Method::paper: break;
  }
  if (!query.paper) return lacks();
  const std::uint16_t bands = query.paper->bands;
  const bool any_bands = std::any_of(data->segments.begin(), data->segments.end(), [&](const auto& seg) {
    return std::any_of(seg->signatures.begin(), seg->signatures.end(), [&](const Signature& s) { return s.bands == bands; });
  });
  if (data->size() > 0 && !any_bands) {
    return make_error(ErrorCode::bad_parameter, "query descriptor has " + std::to_string(bands) +
                                                    " bands; no stored model has that many");
  }
  std::vector<std::uint32_t> all;
  for (const auto& seg : data->segments) {
    all.resize(seg->size());
    for (std::uint32_t r = 0; r < all.size(); ++r) all[r] = r;
    rank_matching<Signature>(
        *seg, seg->signatures, all, *query.paper, [](const Signature& s) { return s.bands; },
        [](const Signature& q, std::span<const Signature> c, const RankOptions& o) { return rank(q, c, o); },
        rank_options, hits);
  }
  return best_of(std::move(hits), rank_options.k);
}

Expected<QueryDescriptors> query_of_stored(const SnapshotData& data, ModelId id, Method method) {
  const auto ref = data.find(id);
  if (!ref) return make_error(ErrorCode::not_found, "no model with id " + std::to_string(id) + " in the index");
  QueryDescriptors query;
  const auto none = [&] {
    return make_error(ErrorCode::not_found,
                      "model " + std::to_string(id) + " has no " + std::string(to_string(method)) + " descriptor");
  };
  switch (method) {
    case Method::paper: query.paper = ref->signature(); break;
    case Method::d2:
      if (const auto* d = ref->d2()) query.d2 = *d;
      else return none();
      break;
    case Method::spectral:
      if (const auto* s = ref->spectral()) query.spectral = *s;
      else return none();
      break;
    case Method::shapedna:
      if (const auto* s = ref->shapedna()) query.shapedna = *s;
      else return none();
      break;
  }
  return query;
}

Expected<std::vector<SnapshotHit>> Snapshot::search_similar(ModelId id, const SearchOptions& options) const {
  return search_like_stored(*data(), id, options,
                            [this](const QueryDescriptors& q, const SearchOptions& o) { return search(q, o); });
}

void drop_self(std::vector<SnapshotHit>& hits, ModelId id, std::size_t k) {
  std::erase_if(hits, [&](const SnapshotHit& h) { return h.id == id; });
  if (k != 0 && hits.size() > k) hits.resize(k);
}

}  // namespace topomatch::index

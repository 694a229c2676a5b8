// Store::collection_options: which descriptor options the stored models were
// made with, read from the heads the schema's triggers count
// (descriptor_heads), never from the blobs themselves.
#include "store_impl.hpp"

#include <algorithm>

namespace topomatch::storage {

namespace {

/// The models whose descriptors were made with one options head.
template <class Options>
struct HeadGroup {
  Options options;
  std::uint64_t models = 0;
  ModelId first = 0;  ///< the lowest id among them (ties go to the older group)
};

template <class Options>
struct HeadGroups {
  std::vector<HeadGroup<Options>> groups;  ///< one per distinct options
  std::uint64_t models = 0;                ///< every row counted, readable head or not
  std::uint64_t outdated = 0;              ///< of another format_version than `current`
  /// The group with the most models (ties: the one with the lowest id), or nullptr.
  const HeadGroup<Options>* most() const {
    const auto it = std::min_element(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
      return a.models != b.models ? a.models > b.models : a.first < b.first;
    });
    return it == groups.end() ? nullptr : &*it;
  }
  std::uint64_t others() const {
    std::uint64_t n = 0;
    for (const auto& g : groups) n += g.models;
    return groups.empty() ? 0 : n - most()->models;
  }
};

/// The descriptor_heads rows of one method grouped by decoded options. An
/// unreadable head is a corrupt model, reported when it is read: it counts
/// in `models` only.
template <class Options, class Decode>
Expected<HeadGroups<Options>> head_groups(sqlite3* db, std::string_view method, std::uint32_t current, Decode decode) {
  auto s = Statement::prepare(db, "SELECT head, models, first_model, format_version FROM descriptor_heads "
                                  "WHERE method = ?1");
  if (!s) return std::unexpected(s.error());
  HeadGroups<Options> out;
  StatementUse use(*s);
  use.bind(1, method);
  int rc;
  while ((rc = use.step()) == SQLITE_ROW) {
    const auto models = static_cast<std::uint64_t>(use.int64(1));
    const ModelId first = use.int64(2);
    out.models += models;
    auto options = decode(use.blob(0));
    if (!options) continue;
    // Any other version, newer (another build) as much as older, is not this build's.
    if (use.int64(3) != static_cast<std::int64_t>(current)) out.outdated += models;
    auto it = std::find_if(out.groups.begin(), out.groups.end(), [&](const auto& g) { return g.options == *options; });
    if (it == out.groups.end()) {
      out.groups.push_back({*options, models, first});
    } else {
      it->models += models;
      it->first = std::min(it->first, first);
    }
  }
  if (rc != SQLITE_DONE) return sqlite_error(db, "collection options of " + std::string(method));
  return out;
}

}  // namespace

Expected<std::optional<CollectionOptions>> Store::collection_options() {
  std::lock_guard lock(impl_->mutex);
  // Only the heads, counted by the schema's triggers: a large collection's
  // blobs are never read here.
  static_assert(descriptor_options_head_bytes == 38 && spectral_options_head_bytes == 28,
                "the descriptor_heads triggers (schema.hpp) cut heads of these lengths");
  const auto topo = head_groups<DescriptorOptions>(impl_->db, "topo", Descriptor::current_format_version,
                                                   [](std::string_view b) { return decode_descriptor_options(b); });
  if (!topo) return std::unexpected(topo.error());
  const auto* best = topo->most();
  if (!best) return std::optional<CollectionOptions>();
  CollectionOptions out;
  out.options = best->options;
  out.models = best->models;
  out.others = topo->others();
  out.outdated = topo->outdated;

  const auto spectral = head_groups<SpectralOptions>(impl_->db, "spectral", SpectralDescriptor::current_format_version,
                                                     [](std::string_view b) { return decode_spectral_options(b); });
  if (!spectral) return std::unexpected(spectral.error());
  out.spectral_outdated = spectral->outdated;
  if (const auto* most = spectral->most()) {
    out.spectral = most->options;
    out.spectral_others = spectral->others();
  }

  auto counts = Statement::prepare(impl_->db,
                                   "SELECT (SELECT count(*) FROM models), "
                                   "(SELECT count(*) FROM descriptors WHERE method = 'shapedna')");
  if (!counts) return std::unexpected(counts.error());
  StatementUse cu(*counts);
  if (cu.step() != SQLITE_ROW) return sqlite_error(impl_->db, "collection counts");
  const auto models = static_cast<std::uint64_t>(cu.int64(0));
  out.spectral_missing = models > spectral->models ? models - spectral->models : 0;
  const auto with_shapedna = static_cast<std::uint64_t>(cu.int64(1));
  out.shapedna_missing = models > with_shapedna ? models - with_shapedna : 0;
  return std::optional<CollectionOptions>(out);
}

}  // namespace topomatch::storage

// Store::collection_options: which descriptor options the stored models were
// made with, read from the heads the schema's triggers count
// (descriptor_heads), never from the blobs themselves.
#include "store_impl.hpp"

#include <algorithm>

namespace topomatch::storage {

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

}  // namespace topomatch::storage

#include "reindex.hpp"

#include "app/existing_database.hpp"
#include "app/progress.hpp"
#include "app/refuse.hpp"
#include "topomatch/base/run_pipeline.hpp"
#include "topomatch/descriptor/analyze.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <variant>

namespace topomatch::cli {
namespace {

namespace st = topomatch::storage;

/// Whether what is stored for the model would come out the same with
/// `wanted`: every method's descriptor there, of this build's format and the
/// wanted options, and every descriptor decoding (a corrupt row is rebuilt,
/// not called up to date; the caller has checked the report).
bool up_to_date(st::Store& store, st::ModelId id, const AnalyzeOptions& wanted) {
  if (!store.validate(id)) return false;
  auto topo = store.descriptor(id);
  if (!topo || topo->format_version != Descriptor::current_format_version || topo->options != wanted.descriptor) return false;
  auto spectral = store.spectral(id);
  if (!spectral || spectral->format_version != SpectralDescriptor::current_format_version ||
      spectral->options != wanted.spectral)
    return false;
  auto infos = store.descriptors(id);
  if (!infos) return false;
  const auto current = [&](Method m, std::uint32_t version) {
    return std::any_of(infos->begin(), infos->end(), [&](const st::DescriptorInfo& i) {
      return i.method == st::descriptor_key(m) && i.format_version == version;
    });
  };
  return current(Method::shapedna, ShapeDnaDescriptor::current_format_version) &&
         current(Method::d2, D2Descriptor::current_format_version);
}

struct Skip {
  std::string why;
};
using Outcome = std::variant<Error, Skip, Analysis>;

/// The stored format of model `id`, and whether its record decodes: the
/// format of a row whose report blob no longer decodes (get refuses it) is
/// read from the row's plain columns, and the row is rebuilt.
struct StoredRow {
  MeshFormat format;
  bool decodes = true;
};
Expected<StoredRow> stored_row(st::Store& store, st::ModelId id) {
  auto record = store.get(id);
  if (record) return StoredRow{record->format, true};
  if (record.error().code != ErrorCode::corrupt_record) return std::unexpected(record.error());
  st::ModelQuery row;
  row.after = id - 1;
  row.limit = 1;
  auto page = store.list(row);
  if (!page) return std::unexpected(page.error());
  if (page->models.empty() || page->models.front().id != id) return std::unexpected(record.error());
  return StoredRow{page->models.front().format, false};
}

Outcome reindex_one(st::Store& store, st::ModelId id, const AnalyzeOptions& options, bool force) {
  auto row = stored_row(store, id);
  if (!row) return row.error();
  if (!force && row->decodes && up_to_date(store, id, options)) return Skip{"up to date"};
  auto bytes = store.mesh_bytes(id);
  if (!bytes) return bytes.error();
  if (!*bytes) return Skip{"no stored mesh bytes (ingested with --no-keep-mesh)"};
  // Parallelism is across models; one thread per extraction avoids oversubscribing.
  auto analysis = analyze(std::as_bytes(std::span((*bytes)->data(), (*bytes)->size())), row->format, options,
                          Execution{1});
  if (!analysis) return analysis.error();
  return std::move(*analysis);
}

}  // namespace

int run_reindex(const ReindexArgs& args) {
  auto store = existing_store(args.db, false);
  if (!store) return refuse(args.db, store.error());
  auto ids = store->ids();
  if (!ids) return refuse(args.db, ids.error());

  AnalyzeOptions options;
  options.descriptor = args.descriptor;
  std::size_t rebuilt = 0, skipped = 0, failed = 0;
  {
    Progress progress("reindex", ids->size(), !args.quiet);
    run_pipeline<Outcome>(
        ids->size(), args.jobs, [&](std::size_t i) {
          return result_or_internal_error<Outcome>([&] { return reindex_one(*store, (*ids)[i], options, args.force); });
        },
        [&](std::size_t i, Outcome&& outcome) {
          const st::ModelId id = (*ids)[i];
          if (auto* analysis = std::get_if<Analysis>(&outcome)) {
            if (auto ok = store->replace_descriptors(id, st::new_model({}, {}, *analysis)); !ok) outcome = ok.error();
            else {
              ++rebuilt;
              std::printf("rebuilt\t%lld\n", static_cast<long long>(id));
            }
          }
          if (auto* skip = std::get_if<Skip>(&outcome)) {
            ++skipped;
            std::printf("skipped\t%lld\t%s\n", static_cast<long long>(id), skip->why.c_str());
          } else if (auto* error = std::get_if<Error>(&outcome)) {
            ++failed;
            std::printf("failed\t%lld\n", static_cast<long long>(id));
            std::cerr << "topomatch: model " << id << ": " << to_string(error->code) << ": " << error->message << "\n";
          }
          std::fflush(stdout);
          progress.advance();
        });
  }
  std::cerr << "reindex: " << rebuilt << " rebuilt, " << skipped << " skipped, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace topomatch::cli

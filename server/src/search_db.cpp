// The --db path of `topomatch search` (issue 5): query extraction with core's
// analyze_file, ranking with the storage snapshot (rank() / rank_d2()).
#include "search_db.hpp"

#include "cli_common.hpp"
#include "topomatch/analyze.hpp"
#include "topomatch/api/json_match.hpp"
#include "topomatch/storage/snapshot.hpp"
#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace topomatch::cli {

int run_search_db(const DbSearchArgs& args) {
  namespace st = topomatch::storage;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(args.db, ec)) {
    return refuse(args.db, Error{ErrorCode::io_error, "no such database file"});
  }
  st::StoreOptions store_options;
  store_options.read_only = true;
  store_options.create = false;
  auto store = st::Store::open(args.db, store_options);
  if (!store) return refuse(args.db, store.error());
  auto snapshot = st::Snapshot::load(*store);
  if (!snapshot) return refuse(args.db, snapshot.error());
  const auto data = snapshot->data();
  if (!data->corrupt.empty()) {
    std::cerr << "topomatch search: " << data->corrupt.size() << " stored model(s) failed validation and are left out\n";
  }

  // The query is described as the stored models were (reindex --bands and the
  // like): descriptors of other bands are never compared.
  auto collection = store->collection_options();
  if (!collection) return refuse(args.db, collection.error());
  AnalyzeOptions analyze_options;
  if (*collection) {
    analyze_options.descriptor = (*collection)->options;
    if ((*collection)->others > 0) {
      std::cerr << "topomatch search: " << (*collection)->others << " stored model(s) have descriptors of other "
                << "options than the " << (*collection)->models << " the query is described like (run reindex)\n";
    }
    if ((*collection)->outdated > 0) {
      std::cerr << "topomatch search: " << (*collection)->outdated << " stored model(s) have descriptors of an older "
                << "format than version " << Descriptor::current_format_version << " (run reindex)\n";
    }
  }
  analyze_options.read = args.read;
  analyze_options.with_d2 = args.method == "d2";
  auto query = analyze_file(args.query, analyze_options);
  if (!query) return refuse(args.query, query.error());

  st::SearchOptions options;
  options.method = args.method == "d2" ? st::Method::d2 : st::Method::topo;
  options.rank.k = args.k;
  options.rank.match = args.match;
  auto hits = snapshot->search(signature(query->topo), query->d2, options);
  if (!hits) return refuse(args.query, hits.error());

  if (args.json) {
    nlohmann::json j;
    j["query"] = args.query.string();
    j["db"] = args.db.string();
    j["method"] = args.method;
    j["options"] = api::match_options_json(args.match);
    j["options"]["k"] = args.k;
    j["models"] = data->size();
    auto& results = j["results"] = nlohmann::json::array();
    for (std::size_t r = 0; r < hits->size(); ++r) {
      const st::SnapshotHit& h = (*hits)[r];
      results.push_back({{"rank", r + 1},
                         {"id", h.id},
                         {"name", h.name},
                         {"label", h.label ? nlohmann::json(*h.label) : nlohmann::json(nullptr)},
                         {"score", h.score},
                         {"saddle_score", h.saddle_score},
                         {"maximum_score", h.maximum_score}});
    }
    // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::printf("rank  score   saddle  maxima  id      label       name\n");
    for (std::size_t r = 0; r < hits->size(); ++r) {
      const st::SnapshotHit& h = (*hits)[r];
      std::printf("%4zu  %.4f  %.4f  %.4f  %-6lld  %-10s  %s\n", r + 1, h.score, h.saddle_score, h.maximum_score,
                  static_cast<long long>(h.id), h.label.value_or("-").c_str(), h.name.c_str());
    }
  }
  return 0;
}

}  // namespace topomatch::cli

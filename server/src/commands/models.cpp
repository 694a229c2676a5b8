#include "models.hpp"

#include "app/existing_database.hpp"
#include "app/refuse.hpp"
#include "topomatch/api/json_model_summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <vector>

namespace topomatch::cli {

namespace st = topomatch::storage;

int run_models(const ModelsArgs& args) {
  auto store = existing_store(args.db, true);
  if (!store) return refuse(args.db, store.error());
  // Without --limit, page through everything.
  std::vector<st::ModelSummary> models;
  std::uint64_t total = 0;
  st::ModelQuery query;
  query.label = args.label;
  query.offset = args.offset;
  query.after = args.after;
  for (;;) {
    const std::uint64_t wanted = args.limit == 0 ? st::ModelQuery::max_page_size
                                                 : std::min<std::uint64_t>(st::ModelQuery::max_page_size,
                                                                           args.limit - models.size());
    query.limit = wanted;
    auto page = store->list(query);
    if (!page) return refuse(args.db, page.error());
    total = page->total;
    models.insert(models.end(), page->models.begin(), page->models.end());
    // The next page by cursor: deep pages cost no more than the first.
    if (!page->models.empty()) query.after = page->models.back().id;
    query.offset = 0;
    if (page->models.size() < wanted || (args.limit != 0 && models.size() >= args.limit)) break;
  }
  if (args.json) {
    nlohmann::json j;
    j["total"] = total;
    j["offset"] = args.offset;
    auto& list = j["models"] = nlohmann::json::array();
    for (const auto& m : models) list.push_back(api::summary_json(m));
    // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }
  std::printf("%-6s  %-12s  %8s  %8s  %-24s  %s\n", "id", "label", "vertices", "faces", "created", "name");
  for (const auto& m : models) {
    std::printf("%-6lld  %-12s  %8llu  %8llu  %-24s  %s\n", static_cast<long long>(m.id),
                m.label.value_or("-").c_str(), static_cast<unsigned long long>(m.vertices),
                static_cast<unsigned long long>(m.faces), m.created.c_str(), m.name.c_str());
  }
  std::fprintf(stderr, "%zu of %llu models\n", models.size(), static_cast<unsigned long long>(total));
  return 0;
}

}  // namespace topomatch::cli

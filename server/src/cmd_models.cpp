// `topomatch models` and `topomatch remove` (issue 5): list and delete what a
// model database holds.
#include "cli_common.hpp"
#include "commands.hpp"

#include "topomatch/api/json_model_summary.hpp"
#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;
namespace st = topomatch::storage;

struct ModelsArgs {
  fs::path db;
  std::optional<std::string> label;
  std::uint64_t offset = 0;
  std::uint64_t limit = 0;  // 0: every model
  bool json = false;
};

Expected<st::Store> open_existing(const fs::path& db, bool read_only) {
  std::error_code ec;
  if (!fs::is_regular_file(db, ec)) return make_error(ErrorCode::io_error, "no such database file");
  st::StoreOptions options;
  options.read_only = read_only;
  options.create = false;
  return st::Store::open(db, options);
}

int run_models(const ModelsArgs& args) {
  auto store = open_existing(args.db, true);
  if (!store) return refuse(args.db, store.error());
  // Without --limit, page through everything.
  std::vector<st::ModelSummary> models;
  std::uint64_t total = 0;
  st::ModelQuery query;
  query.label = args.label;
  query.offset = args.offset;
  for (;;) {
    const std::uint64_t wanted = args.limit == 0 ? st::ModelQuery::max_page_size
                                                 : std::min<std::uint64_t>(st::ModelQuery::max_page_size,
                                                                           args.limit - models.size());
    query.limit = wanted;
    auto page = store->list(query);
    if (!page) return refuse(args.db, page.error());
    total = page->total;
    models.insert(models.end(), page->models.begin(), page->models.end());
    query.offset += page->models.size();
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

int run_remove(const fs::path& db, const std::vector<st::ModelId>& ids) {
  auto store = open_existing(db, false);
  if (!store) return refuse(db, store.error());
  int code = 0;
  for (st::ModelId id : ids) {
    if (auto ok = store->remove(id); !ok) {
      code = refuse(db, ok.error());
      continue;
    }
    std::printf("removed\t%lld\n", static_cast<long long>(id));
  }
  return code;
}

}  // namespace

void add_models_command(CLI::App& app) {
  auto args = std::make_shared<ModelsArgs>();
  auto* cmd = app.add_subcommand("models", "List the models of a database");
  cmd->add_option("--db", args->db, "The database file")->required();
  cmd->add_option("--label", args->label, "Only models with this class label");
  cmd->add_option("--offset", args->offset, "Skip this many models (in id order)")->capture_default_str();
  cmd->add_option("--limit", args->limit, "Show at most this many; 0 = all")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON: {total, offset, models: [...]}");
  cmd->callback([args] { exit_code() = run_models(*args); });

  auto db = std::make_shared<fs::path>();
  auto ids = std::make_shared<std::vector<st::ModelId>>();
  auto* remove = app.add_subcommand("remove", "Delete models (with their descriptors and mesh bytes) by id");
  remove->add_option("--db", *db, "The database file")->required();
  remove->add_option("ids", *ids, "Model ids, as `topomatch models` shows them")->required();
  remove->callback([db, ids] { exit_code() = run_remove(*db, *ids); });
}

}  // namespace topomatch::cli

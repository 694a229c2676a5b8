// `topomatch reindex` (issue 5): rebuild descriptors from the stored mesh bytes
// after the descriptor format or options changed, without re-uploading.
#include "cli_common.hpp"
#include "commands.hpp"
#include "eval_extract.hpp"
#include "ingest_pipeline.hpp"

#include "topomatch/analyze.hpp"
#include "topomatch/storage/store.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <variant>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;
namespace st = topomatch::storage;

struct ReindexArgs {
  fs::path db;
  unsigned jobs = 2;
  bool force = false;
  bool quiet = false;
  DescriptorOptions descriptor;
};

/// Whether a stored descriptor would come out the same with `wanted`
/// (threads only change the speed, not the result).
bool up_to_date(const Descriptor& stored, const DescriptorOptions& wanted) {
  const DescriptorOptions& o = stored.options;
  return stored.format_version == Descriptor::current_format_version &&
         o.depth_first_check == wanted.depth_first_check && o.bands == wanted.bands && o.g_sum == wanted.g_sum &&
         o.min_branch_length == wanted.min_branch_length && o.min_branch_area == wanted.min_branch_area;
}

struct Skip {
  std::string why;
};
using Outcome = std::variant<Error, Skip, Analysis>;

Outcome reindex_one(st::Store& store, st::ModelId id, const AnalyzeOptions& options, bool force) {
  auto record = store.get(id);
  if (!record) return record.error();
  if (!force) {
    auto stored = store.descriptor(id);
    if (stored && up_to_date(*stored, options.descriptor)) return Skip{"up to date"};
  }
  auto bytes = store.mesh_bytes(id);
  if (!bytes) return bytes.error();
  if (!*bytes) return Skip{"no stored mesh bytes (ingested with --no-keep-mesh)"};
  auto analysis = analyze(std::as_bytes(std::span((*bytes)->data(), (*bytes)->size())), record->format, options);
  if (!analysis) return analysis.error();
  return std::move(*analysis);
}


int run_reindex(const ReindexArgs& args) {
  std::error_code ec;
  if (!fs::is_regular_file(args.db, ec)) return refuse(args.db, Error{ErrorCode::io_error, "no such database file"});
  st::StoreOptions store_options;
  store_options.create = false;
  auto store = st::Store::open(args.db, store_options);
  if (!store) return refuse(args.db, store.error());
  auto ids = store->ids();
  if (!ids) return refuse(args.db, ids.error());

  AnalyzeOptions options;
  options.descriptor = args.descriptor;
  options.descriptor.threads = 1;
  std::size_t rebuilt = 0, skipped = 0, failed = 0;
  {
    RateProgress progress("reindex", ids->size(), !args.quiet);
    run_pipeline<Outcome>(
        ids->size(), args.jobs, [&](std::size_t i) {
          return result_or_internal_error<Outcome>([&] { return reindex_one(*store, (*ids)[i], options, args.force); });
        },
        [&](std::size_t i, Outcome&& outcome) {
          const st::ModelId id = (*ids)[i];
          if (auto* analysis = std::get_if<Analysis>(&outcome)) {
            if (auto ok = store->replace_descriptors(id, analysis->topo, analysis->d2); !ok) outcome = ok.error();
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

}  // namespace

void add_reindex_command(CLI::App& app) {
  auto args = std::make_shared<ReindexArgs>();
  auto* cmd = app.add_subcommand("reindex", "Rebuild stored descriptors from the stored mesh bytes");
  cmd->add_option("--db", args->db, "The database file")->required();
  cmd->add_option("--jobs", args->jobs, "Models extracted at the same time")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Rebuild every model, not only those of an older format or other options");
  cmd->add_option("--bands", args->descriptor.bands, "n, the dimension of the curvature vector V(t)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_flag("!--no-depth-first-check", args->descriptor.depth_first_check,
                "Plain LSD without the depth-first check (Table 3)");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->callback([args] { exit_code() = run_reindex(*args); });
}

}  // namespace topomatch::cli

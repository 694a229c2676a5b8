// `topomatch ingest` (issue 5): mesh files and folders into the SQLite index,
// extracted in parallel, committed by one thread, one model per transaction.
// Output contract (tests read it): one line per file on stdout once its fate
// is final, tab-separated,
//   committed <id> <sha256> <file>     the model was stored (and is durable)
//   exists    <id> <sha256> <file>     identical bytes were already stored
//   failed    -    -        <file>     the reason is on stderr
// and on stderr the progress line, one refusal line per bad file and a summary.
#include "cli_common.hpp"
#include "commands.hpp"
#include "eval_extract.hpp"
#include "eval_labels.hpp"
#include "ingest_pipeline.hpp"

#include "topomatch/analyze.hpp"
#include "topomatch/sha256.hpp"
#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <variant>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;
namespace st = topomatch::storage;

struct IngestArgs {
  fs::path db;
  std::vector<fs::path> inputs;
  std::vector<fs::path> labels;
  std::string label_column = "class";
  unsigned jobs = 2;
  bool no_keep_mesh = false;
  bool quiet = false;
  ReadOptions read;
};

bool has_mesh_extension(const fs::path& p) { return mesh_format_from_name(p.extension().string()).has_value(); }

/// Files named directly (whatever their extension: a wrong one is reported as
/// that file's failure) and mesh files found under folders, recursively; sorted
/// per argument, without repeats.
Expected<std::vector<fs::path>> input_files(const std::vector<fs::path>& inputs) {
  std::vector<fs::path> files;
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(input, fs::directory_options::skip_permission_denied, ec);
           !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (it->is_regular_file(ec) && has_mesh_extension(it->path())) found.push_back(it->path());
      }
      if (ec) return make_error(ErrorCode::io_error, "cannot list " + input.string() + ": " + ec.message());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(input, ec)) {
      files.push_back(input);
    } else {
      return make_error(ErrorCode::io_error, "no such file or folder: " + input.string());
    }
  }
  std::vector<fs::path> unique;
  std::vector<fs::path> seen;
  for (const auto& f : files) {
    std::error_code ec;
    fs::path key = fs::weakly_canonical(f, ec);
    if (ec) key = f.lexically_normal();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    unique.push_back(f);
  }
  return unique;
}

/// Labels by canonical path, and by file name when that name is unique over
/// every labels file (so a CSV may name files relative to its own folder).
class LabelIndex {
public:
  Expected<void> add(const fs::path& csv, std::string_view column) {
    auto rows = labeled_files(csv, csv.parent_path(), column);
    if (!rows) return std::unexpected(rows.error());
    for (const auto& row : *rows) {
      by_path_[canonical_key(row.file)] = row.label;
      const std::string name = row.file.filename().string();
      auto [it, inserted] = by_name_.try_emplace(name, row.label);
      if (!inserted && it->second != row.label) ambiguous_.push_back(name);
    }
    return {};
  }

  std::optional<std::string> label(const fs::path& file) const {
    if (auto it = by_path_.find(canonical_key(file)); it != by_path_.end()) return it->second;
    const std::string name = file.filename().string();
    if (std::find(ambiguous_.begin(), ambiguous_.end(), name) != ambiguous_.end()) return std::nullopt;
    if (auto it = by_name_.find(name); it != by_name_.end()) return it->second;
    return std::nullopt;
  }

private:
  // Never throws (label() runs on ingest's worker threads): a path that cannot
  // be resolved is keyed by its lexical form.
  static std::string canonical_key(const fs::path& file) {
    std::error_code ec;
    fs::path key = fs::weakly_canonical(file, ec);
    return (ec ? file.lexically_normal() : key).string();
  }
  std::map<std::string, std::string> by_path_, by_name_;
  std::vector<std::string> ambiguous_;
};

struct Existing {
  st::ModelId id;
  std::string sha256;
};
using Outcome = std::variant<Error, Existing, st::NewModel>;

Expected<std::string> file_bytes(const fs::path& path, std::uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::io_error, "cannot open the file");
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return make_error(ErrorCode::input_too_large, std::to_string(size) + " bytes, over the limit of " +
                                                       std::to_string(max_bytes));
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return make_error(ErrorCode::io_error, "read failed");
  return bytes;
}

Outcome ingest_one(const fs::path& file, st::Store& store, const LabelIndex& labels, const AnalyzeOptions& options) {
  auto bytes = file_bytes(file, options.read.max_bytes);
  if (!bytes) return bytes.error();
  const std::string sha = sha256_hex(std::as_bytes(std::span(bytes->data(), bytes->size())));
  // Re-runs skip what is stored without extracting it again.
  auto existing = store.find_by_sha256(sha);
  if (!existing) return existing.error();
  if (*existing) return Existing{**existing, sha};
  auto analysis = analyze(std::as_bytes(std::span(bytes->data(), bytes->size())),
                          mesh_format_from_name(file.extension().string()), options);
  if (!analysis) return analysis.error();
  std::error_code ec;
  fs::path source = fs::absolute(file, ec);
  if (ec) source = file;
  // File names are bytes, not necessarily UTF-8: the strict dump would throw.
  const nlohmann::json metadata = {{"source", source.lexically_normal().string()}};
  return st::new_model(file.filename().string(), std::move(*bytes), *analysis, labels.label(file),
                       metadata.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}


void print_line(std::string_view what, std::optional<st::ModelId> id, std::string_view sha, const fs::path& file) {
  // One write per line, flushed at once: a reader of a killed run sees whole lines.
  const std::string line = std::string(what) + "\t" + (id ? std::to_string(*id) : "-") + "\t" +
                           (sha.empty() ? "-" : std::string(sha)) + "\t" + file.string() + "\n";
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

int run_ingest(const IngestArgs& args) {
  auto files = input_files(args.inputs);
  if (!files) return refuse(args.inputs.empty() ? fs::path("ingest") : args.inputs.front(), files.error());
  LabelIndex labels;
  for (const auto& csv : args.labels) {
    if (auto ok = labels.add(csv, args.label_column); !ok) return refuse(csv, ok.error());
  }
  st::StoreOptions store_options;
  store_options.keep_mesh = !args.no_keep_mesh;
  auto store = st::Store::open(args.db, store_options);
  if (!store) return refuse(args.db, store.error());

  AnalyzeOptions options;
  options.read = args.read;
  // Parallelism is across files; one thread per extraction avoids oversubscribing.
  options.descriptor.threads = 1;

  std::size_t ingested = 0, skipped = 0;
  std::vector<std::pair<fs::path, Error>> failures;
  {
    RateProgress progress("ingest", files->size(), !args.quiet);
    run_pipeline<Outcome>(
        files->size(), args.jobs, [&](std::size_t i) {
          return result_or_internal_error<Outcome>([&] { return ingest_one((*files)[i], *store, labels, options); });
        },
        [&](std::size_t i, Outcome&& outcome) {
          const fs::path& file = (*files)[i];
          if (auto* model = std::get_if<st::NewModel>(&outcome)) {
            auto put = store->put(*model);
            if (!put) {
              outcome = put.error();
            } else if (put->existed) {
              outcome = Existing{put->id, model->sha256};
            } else {
              ++ingested;
              print_line("committed", put->id, model->sha256, file);
            }
          }
          if (auto* existing = std::get_if<Existing>(&outcome)) {
            ++skipped;
            print_line("exists", existing->id, existing->sha256, file);
          } else if (auto* error = std::get_if<Error>(&outcome)) {
            print_line("failed", std::nullopt, {}, file);
            failures.emplace_back(file, *error);
          }
          progress.advance();
        });
  }
  for (const auto& [file, error] : failures) std::cerr << "topomatch: " << refusal_line(file, error) << "\n";
  std::cerr << "ingest: " << ingested << " ingested, " << skipped << " skipped (already stored), " << failures.size()
            << " failed; " << store->count().value_or(0) << " models in " << args.db.string() << "\n";
  return failures.empty() ? 0 : 1;
}

}  // namespace

void add_ingest_command(CLI::App& app) {
  auto args = std::make_shared<IngestArgs>();
  auto* cmd = app.add_subcommand("ingest", "Store mesh files (and folders of them) in a model database");
  cmd->add_option("--db", args->db, "The database file (created when missing)")->required();
  cmd->add_option("paths", args->inputs, "Mesh files, and folders searched recursively for mesh files")->required();
  cmd->add_option("--labels", args->labels,
                  "CSV with a header row naming a `file` column (relative to the CSV's folder) and a class "
                  "column; may be given several times")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile);
  cmd->add_option("--label-column", args->label_column, "The class column of --labels")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Files extracted at the same time")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--no-keep-mesh", args->no_keep_mesh, "Do not store the mesh bytes (reindex then cannot rebuild)");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_ingest(*args); });
}

}  // namespace topomatch::cli

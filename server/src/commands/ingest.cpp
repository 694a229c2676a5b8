#include "ingest.hpp"

#include "app/progress.hpp"
#include "app/refuse.hpp"
#include "topomatch/base/read_file.hpp"
#include "topomatch/base/run_pipeline.hpp"
#include "topomatch/base/sha256.hpp"
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/eval/labels.hpp"
#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <variant>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;
namespace st = topomatch::storage;

bool has_mesh_extension(const fs::path& p) { return mesh_format_from_name(p.extension().string()).has_value(); }

/// A file to ingest and how it is recorded: its path relative to the folder
/// the admin named, or its name when the file itself was named. Never the
/// absolute path, which would show every client the server's directory layout.
struct InputFile {
  fs::path path;
  fs::path recorded;
};

/// Files named directly (whatever their extension: a wrong one is reported as
/// that file's failure) and mesh files found under folders, recursively; sorted
/// per argument, without repeats.
Expected<std::vector<InputFile>> input_files(const std::vector<fs::path>& inputs) {
  std::vector<InputFile> files;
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
      for (const auto& f : found) files.push_back({f, f.lexically_relative(input)});
    } else if (fs::exists(input, ec)) {
      files.push_back({input, input.filename()});
    } else {
      return make_error(ErrorCode::io_error, "no such file or folder: " + input.string());
    }
  }
  std::vector<InputFile> unique;
  std::vector<fs::path> seen;
  for (const auto& f : files) {
    std::error_code ec;
    fs::path key = fs::weakly_canonical(f.path, ec);
    if (ec) key = f.path.lexically_normal();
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
    auto rows = eval::labeled_files(csv, csv.parent_path(), column);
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

Outcome ingest_one(const InputFile& input, st::Store& store, const LabelIndex& labels, const AnalyzeOptions& options) {
  const fs::path& file = input.path;
  auto bytes = read_file(file, options.read.max_bytes);
  if (!bytes) return bytes.error();
  const std::string sha = sha256_hex(std::as_bytes(std::span(bytes->data(), bytes->size())));
  // Re-runs skip what is stored without extracting it again.
  auto existing = store.find_by_sha256(sha);
  if (!existing) return existing.error();
  if (*existing) return Existing{**existing, sha};
  // Parallelism is across files; one thread per extraction avoids oversubscribing.
  auto analysis = analyze(std::as_bytes(std::span(bytes->data(), bytes->size())),
                          mesh_format_from_name(file.extension().string()), options, Execution{1});
  if (!analysis) return analysis.error();
  // File names are bytes, not necessarily UTF-8: the strict dump would throw.
  const nlohmann::json metadata = {{"source", "cli"}, {"path", input.recorded.lexically_normal().string()}};
  return st::new_model(file.filename().string(), std::move(*bytes), *analysis, labels.label(file),
                       metadata.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

void print_line(Progress& progress, std::string_view what, std::optional<st::ModelId> id, std::string_view sha,
                const fs::path& file) {
  // One write per line, flushed at once: a reader of a killed run sees whole
  // lines; on a terminal never glued to the progress line.
  const std::string line = std::string(what) + "\t" + (id ? std::to_string(*id) : "-") + "\t" +
                           (sha.empty() ? "-" : std::string(sha)) + "\t" + file.string() + "\n";
  progress.print(line, stdout);
}

}  // namespace

int run_ingest(const IngestArgs& args) {
  auto files = input_files(args.inputs);
  if (!files) return refuse(args.inputs.empty() ? fs::path("ingest") : args.inputs.front(), files.error());
  LabelIndex labels;
  for (const auto& csv : args.labels) {
    if (auto ok = labels.add(csv, args.label_column); !ok) return refuse(csv, ok.error());
  }
  // A labels file beside the meshes is read only when asked for: say so.
  if (args.labels.empty())
    for (const auto& input : args.inputs) {
      std::error_code ec;
      if (fs::is_directory(input, ec) && fs::is_regular_file(input / "labels.csv", ec))
        warn(input / "labels.csv", "not read: the models are stored without labels (pass --labels " +
                                       (input / "labels.csv").string() + " to label them)");
    }
  st::StoreOptions store_options;
  store_options.keep_mesh = !args.no_keep_mesh;
  auto store = st::Store::open(args.db, store_options);
  if (!store) return refuse(args.db, store.error());

  AnalyzeOptions options;
  options.read = args.read;

  std::size_t ingested = 0, skipped = 0;
  std::vector<std::pair<fs::path, Error>> failures;
  {
    Progress progress("ingest", files->size(), !args.quiet);
    run_pipeline<Outcome>(
        files->size(), args.jobs, [&](std::size_t i) {
          return result_or_internal_error<Outcome>([&] { return ingest_one((*files)[i], *store, labels, options); });
        },
        [&](std::size_t i, Outcome&& outcome) {
          const fs::path& file = (*files)[i].path;
          if (auto* model = std::get_if<st::NewModel>(&outcome)) {
            auto put = store->put(*model);
            if (!put) {
              outcome = put.error();
            } else if (put->existed) {
              outcome = Existing{put->id, model->sha256};
            } else {
              ++ingested;
              print_line(progress, "committed", put->id, model->sha256, file);
            }
          }
          if (auto* existing = std::get_if<Existing>(&outcome)) {
            ++skipped;
            print_line(progress, "exists", existing->id, existing->sha256, file);
          } else if (auto* error = std::get_if<Error>(&outcome)) {
            print_line(progress, "failed", std::nullopt, {}, file);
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

}  // namespace topomatch::cli

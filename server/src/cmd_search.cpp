// `topomatch search`: rank mesh files (or, with --db, a database) by their
// similarity to a query mesh (issue 4; the database path is issue 5's).
#include "cli_common.hpp"
#include "commands.hpp"
#include "eval_extract.hpp"
#include "search_db.hpp"

#include "topomatch/api/json_match.hpp"
#include "topomatch/rank.hpp"
#include "topomatch/sha256.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <span>

namespace topomatch::cli {

namespace {

namespace fs = std::filesystem;

struct SearchArgs {
  fs::path query;
  std::vector<fs::path> targets;
  fs::path db;
  std::size_t k = 10;
  MatchOptions match;
  std::string method = "topo";
  bool json = false;
  unsigned jobs = 2;
  ReadOptions read;
};

bool is_mesh_file(const fs::path& p) {
  return fs::is_regular_file(p) && mesh_format_from_name(p.extension().string()).has_value();
}

/// The targets as files: a folder contributes its mesh files (by extension,
/// not recursing), sorted by name so that ties rank the same on every run.
Expected<std::vector<fs::path>> collection_files(const std::vector<fs::path>& targets) {
  std::vector<fs::path> files;
  for (const fs::path& t : targets) {
    std::error_code ec;
    if (fs::is_directory(t, ec)) {
      std::vector<fs::path> in_dir;
      for (const auto& entry : fs::directory_iterator(t, ec))
        if (is_mesh_file(entry.path())) in_dir.push_back(entry.path());
      if (ec) return make_error(ErrorCode::io_error, "cannot list " + t.string() + ": " + ec.message());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::exists(t, ec)) {
      files.push_back(t);
    } else {
      return make_error(ErrorCode::io_error, "no such file or folder: " + t.string());
    }
  }
  return files;
}

enum class SameAsQuery { no, same_file, same_content };

std::string_view reason_name(SameAsQuery why) noexcept {
  return why == SameAsQuery::same_file ? "same_file" : why == SameAsQuery::same_content ? "same_content" : "no";
}

std::optional<std::string> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return bytes;
}

/// Tells whether a collection file is the query: a search over files never
/// ranks the query against itself (it would always come first with score 1).
/// Same file is path identity (fs::equivalent: other spellings, symlinks and
/// hard links all count); same content is byte equality by SHA-256, hashed
/// only for files of the query's size. A file that cannot be read here is
/// not the query: its extraction reports the problem.
class QueryIdentity {
public:
  explicit QueryIdentity(fs::path query) : query_(std::move(query)) {
    std::error_code ec;
    size_ = fs::file_size(query_, ec);
    if (ec) size_.reset();
  }

  SameAsQuery of(const fs::path& file) {
    std::error_code ec;
    if (fs::equivalent(file, query_, ec) && !ec) return SameAsQuery::same_file;
    if (!size_) return SameAsQuery::no;
    auto size = fs::file_size(file, ec);
    if (ec || size != *size_) return SameAsQuery::no;
    if (!query_hash_) {
      auto bytes = file_bytes(query_);
      if (!bytes) return SameAsQuery::no;
      query_hash_ = sha256(std::as_bytes(std::span(bytes->data(), bytes->size())));
    }
    auto bytes = file_bytes(file);
    if (!bytes) return SameAsQuery::no;
    return sha256(std::as_bytes(std::span(bytes->data(), bytes->size()))) == *query_hash_ ? SameAsQuery::same_content
                                                                                            : SameAsQuery::no;
  }

private:
  fs::path query_;
  std::optional<std::uintmax_t> size_;
  std::optional<std::array<std::uint8_t, 32>> query_hash_;
};

int run_search(const SearchArgs& args) {
  auto files = collection_files(args.targets);
  if (!files) {
    std::cerr << "topomatch search: " << to_string(files.error().code) << ": " << files.error().message << "\n";
    return 1;
  }
  ExtractOptions extract;
  extract.jobs = args.jobs;
  extract.analyze.read = args.read;
  extract.analyze.with_d2 = args.method == "d2";
  const std::vector<ExtractJob> query_job{ExtractJob{args.query, Variant::original}};
  auto query = extract_all(query_job, extract);
  if (!query[0]) return refuse(args.query, query[0].error());
  std::vector<ExtractJob> jobs;
  nlohmann::json excluded = nlohmann::json::array();
  QueryIdentity query_identity(args.query);
  for (const auto& f : *files) {
    if (auto same = query_identity.of(f); same != SameAsQuery::no) {
      std::cerr << "topomatch search: left out " << f.string() << ": it is the query ("
                << (same == SameAsQuery::same_file ? "same file" : "same content") << ")\n";
      excluded.push_back({{"file", f.string()}, {"reason", std::string(reason_name(same))}});
      continue;
    }
    jobs.push_back(ExtractJob{f, Variant::original});
  }
  if (jobs.size() > 20) extract.progress_label = "extracting";
  const auto features = extract_all(jobs, extract);

  // Refused collection files are reported and left out; the search goes on.
  std::vector<std::size_t> file_of;
  std::vector<Signature> signatures;
  std::vector<D2Descriptor> histograms;
  nlohmann::json skipped = nlohmann::json::array();
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (!features[i]) {
      std::cerr << "topomatch search: skipped " << refusal_line(jobs[i].file, features[i].error()) << "\n";
      skipped.push_back({{"file", jobs[i].file.string()},
                         {"error", {{"code", std::string(to_string(features[i].error().code))},
                                    {"message", features[i].error().message}}}});
      continue;
    }
    file_of.push_back(i);
    signatures.push_back(features[i]->signature);
    histograms.push_back(features[i]->d2);
  }
  RankOptions options;
  options.k = args.k;
  options.match = args.match;
  const auto hits = args.method == "d2" ? rank_d2(query[0]->d2, histograms, options)
                                        : rank(query[0]->signature, signatures, options);

  if (args.json) {
    nlohmann::json j;
    j["query"] = args.query.string();
    j["method"] = args.method;
    j["options"] = api::match_options_json(args.match);
    j["options"]["k"] = args.k;
    auto& results = j["results"] = nlohmann::json::array();
    for (std::size_t r = 0; r < hits.size(); ++r) {
      auto hit = api::ranked_hit_json(hits[r]);
      hit["rank"] = r + 1;
      hit["file"] = jobs[file_of[hits[r].index]].file.string();
      results.push_back(hit);
    }
    j["excluded"] = excluded;
    j["skipped"] = skipped;
    // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::printf("rank  score   saddle  maxima  file\n");
    for (std::size_t r = 0; r < hits.size(); ++r)
      std::printf("%4zu  %.4f  %.4f  %.4f  %s\n", r + 1, hits[r].score, hits[r].saddle_score, hits[r].maximum_score,
                  jobs[file_of[hits[r].index]].file.string().c_str());
  }
  return 0;
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto args = std::make_shared<SearchArgs>();
  auto* cmd = app.add_subcommand("search", "Rank mesh files by similarity to a query mesh");
  cmd->add_option("query", args->query, "The query mesh (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("targets", args->targets,
                  "Mesh files and folders of mesh files to rank (or --db). The query itself is left out: any "
                  "target that is the same file (path identity: another path, a symlink or a hard link to it) "
                  "or has the same content (SHA-256 of the bytes equal to the query's)");
  cmd->add_option("--db", args->db,
                  "Rank the models of this database instead of target files (all of them: a stored copy of "
                  "the query is ranked too)");
  cmd->add_option("-k", args->k, "Results shown; 0 = all")->capture_default_str();
  add_match_options(*cmd, args->match);
  cmd->add_option("--method", args->method, "topo (the paper's) or d2 (the baseline)")
      ->check(CLI::IsMember({"topo", "d2"}))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print the results as JSON");
  cmd->add_option("--jobs", args->jobs, "Files extracted at the same time")->check(CLI::Range(1u, 256u))->capture_default_str();
  add_read_options(*cmd, args->read);
  cmd->callback([args] {
    if (!args->db.empty() && !args->targets.empty()) {
      std::cerr << "topomatch search: give target files or --db, not both\n";
      exit_code() = 1;
    } else if (!args->db.empty()) {
      exit_code() = run_search_db(
          {args->query, args->db, args->k, args->match, args->method, args->json, args->read});
    } else if (args->targets.empty()) {
      std::cerr << "topomatch search: give target files or folders, or --db\n";
      exit_code() = 1;
    } else {
      exit_code() = run_search(*args);
    }
  });
}

}  // namespace topomatch::cli

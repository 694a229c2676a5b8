#include "search.hpp"

#include "app/existing_database.hpp"
#include "app/progress.hpp"
#include "app/refuse.hpp"
#include "topomatch/api/json_hit.hpp"
#include "topomatch/api/json_match.hpp"
#include "topomatch/base/read_file.hpp"
#include "topomatch/base/run_pipeline.hpp"
#include "topomatch/base/sha256.hpp"
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/index/snapshot.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <optional>
#include <span>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;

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
  auto bytes = read_file(path);
  if (!bytes) return std::nullopt;
  return std::move(*bytes);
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

/// Ranks `query` against in-memory descriptors by `method`.
std::vector<RankedHit> ranked(Method method, const index::QueryDescriptors& query,
                              const std::vector<index::QueryDescriptors>& collection, const RankOptions& options) {
  const auto column = [&](auto member) {
    std::vector<std::decay_t<decltype(*(collection.front().*member))>> values;
    for (const auto& c : collection) values.push_back(*(c.*member));
    return values;
  };
  if (collection.empty()) return {};
  switch (method) {
    case Method::spectral: return rank_spectral(*query.spectral, column(&index::QueryDescriptors::spectral), options);
    case Method::shapedna: return rank_shapedna(*query.shapedna, column(&index::QueryDescriptors::shapedna), options);
    case Method::d2: return rank_d2(*query.d2, column(&index::QueryDescriptors::d2), options);
    case Method::paper: break;
  }
  return rank(*query.paper, column(&index::QueryDescriptors::paper), options);
}

/// The ranking as a table (rank, score, the method's terms, what each hit
/// is) or JSON ({query, method, options, results, ...}).
template <class HitJson, class Score, class Terms, class Name, class Extra>
void print_hits(const SearchArgs& args, Method method, std::size_t count, HitJson hit_json, Score score, Terms terms,
                Name name, Extra extra) {
  const auto names = term_names(method);
  if (args.json) {
    nlohmann::json j;
    j["query"] = args.query.string();
    j["method"] = std::string(to_string(method));
    j["options"] = api::match_options_json(args.match);
    j["options"]["k"] = args.k;
    if (method == Method::spectral) {
      j["options"]["expand"] = !args.no_expansion;
      j["options"]["shape"] = !args.no_shape;
      j["options"]["diffuse"] = !args.no_diffusion && !args.db.empty();
    }
    extra(j);
    auto& results = j["results"] = nlohmann::json::array();
    for (std::size_t r = 0; r < count; ++r) {
      nlohmann::json hit;
      hit_json(r, hit);
      hit["rank"] = r + 1;
      results.push_back(std::move(hit));
    }
    // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return;
  }
  std::printf("rank  score ");
  for (const auto n : names) std::printf("  %-8.8s", std::string(n).c_str());
  std::printf("  model\n");
  for (std::size_t r = 0; r < count; ++r) {
    std::printf("%4zu  %.4f", r + 1, score(r));
    const auto t = terms(r);
    for (std::size_t k = 0; k < names.size(); ++k) std::printf("  %-8.4f", t[k]);
    std::printf("  %s\n", name(r).c_str());
  }
}

int search_files(const SearchArgs& args, Method method) {
  auto files = collection_files(args.targets);
  if (!files) return refuse("search", files.error());
  AnalyzeOptions options;
  options.read = args.read;
  options = analyze_options_for(method, options);
  auto query = analyze_file(args.query, options);
  if (!query) return refuse(args.query, query.error());
  std::vector<fs::path> jobs;
  nlohmann::json excluded = nlohmann::json::array();
  QueryIdentity query_identity(args.query);
  for (const auto& f : *files) {
    if (auto same = query_identity.of(f); same != SameAsQuery::no) {
      warn(f, std::string("left out: it is the query (") + (same == SameAsQuery::same_file ? "same file" : "same content") + ")");
      excluded.push_back({{"file", f.string()}, {"reason", std::string(reason_name(same))}});
      continue;
    }
    jobs.push_back(f);
  }
  std::vector<Expected<Analysis>> analyses(jobs.size(), make_error(ErrorCode::internal_error, "not extracted"));
  {
    Progress progress("extracting", jobs.size(), jobs.size() > 20);
    // Files in parallel already fill the cores: one thread per extraction.
    run_pipeline<Expected<Analysis>>(
        jobs.size(), args.jobs,
        [&](std::size_t i) {
          return result_or_internal_error<Expected<Analysis>>([&] { return analyze_file(jobs[i], options, Execution{1}); });
        },
        [&](std::size_t i, Expected<Analysis>&& analysis) {
          analyses[i] = std::move(analysis);
          progress.advance();
        });
  }

  // Refused collection files are reported and left out; the search goes on.
  std::vector<std::size_t> file_of;
  index::QueryDescriptors query_forms = index::query_descriptors(*query);
  std::vector<index::QueryDescriptors> collection;
  nlohmann::json skipped = nlohmann::json::array();
  for (std::size_t i = 0; i < analyses.size(); ++i) {
    if (!analyses[i]) {
      warn(jobs[i], "skipped: " + std::string(to_string(analyses[i].error().code)) + ": " + analyses[i].error().message);
      skipped.push_back({{"file", jobs[i].string()},
                         {"error", {{"code", std::string(to_string(analyses[i].error().code))},
                                    {"message", analyses[i].error().message}}}});
      continue;
    }
    file_of.push_back(i);
    collection.push_back(index::query_descriptors(*analyses[i]));
  }
  RankOptions rank_options;
  rank_options.k = args.k;
  rank_options.expand = !args.no_expansion;
  rank_options.shape.enabled = !args.no_shape;
  rank_options.match = args.match;
  const auto hits = ranked(method, query_forms, collection, rank_options);
  print_hits(args, method, hits.size(), [&](std::size_t r, nlohmann::json& hit) {
    hit = api::ranked_hit_json(hits[r], method);
    hit["file"] = jobs[file_of[hits[r].index]].string();
  }, [&](std::size_t r) { return hits[r].score; }, [&](std::size_t r) { return hits[r].terms; },
     [&](std::size_t r) { return jobs[file_of[hits[r].index]].string(); },
     [&](nlohmann::json& j) {
       j["excluded"] = excluded;
       j["skipped"] = skipped;
     });
  return 0;
}

int search_db(const SearchArgs& args, Method method) {
  auto index = existing_index(args.db, true, true, method == Method::spectral && !args.no_diffusion);
  if (!index) return refuse(args.db, index.error());
  for (const std::string& warning : index->warnings()) warn(args.db, warning);
  const auto data = index->snapshot();
  // The query is described as the stored models were (reindex --bands and the
  // like): descriptors of other options are never compared.
  AnalyzeOptions analyze_options;
  if (index->collection()) {
    analyze_options.descriptor = index->collection()->options;
    if (index->collection()->spectral) analyze_options.spectral = *index->collection()->spectral;
  }
  analyze_options.read = args.read;
  auto query = analyze_file(args.query, analyze_options_for(method, analyze_options));
  if (!query) return refuse(args.query, query.error());

  index::SearchOptions options;
  options.method = method;
  options.rank.k = args.k;
  options.rank.expand = !args.no_expansion;
  options.rank.shape.enabled = !args.no_shape;
  options.rank.match = args.match;
  options.diffuse = !args.no_diffusion;
  options.exact = args.exact;
  options.candidates = args.candidates;
  auto hits = index->search(index::query_descriptors(*query), options);
  if (!hits) return refuse(args.query, hits.error());
  print_hits(args, method, hits->size(), [&](std::size_t r, nlohmann::json& hit) { hit = api::hit_json((*hits)[r], method); }, [&](std::size_t r) { return (*hits)[r].score; }, [&](std::size_t r) { return (*hits)[r].terms; },
     [&](std::size_t r) {
       const index::SnapshotHit& h = (*hits)[r];
       return std::to_string(h.id) + "  " + h.label.value_or("-") + "  " + h.name;
     },
     [&](nlohmann::json& j) {
       j["db"] = args.db.string();
       j["models"] = data->size();
       j["prefiltered"] = index->prefiltered(options);
     });
  return 0;
}

}  // namespace

int run_search(const SearchArgs& args) {
  const auto method = method_from_name(args.method);
  if (!method)
    return refuse("search", Error{ErrorCode::bad_parameter, "unknown method '" + args.method +
                                                                "' (spectral, paper, shapedna, d2)"});
  if (!args.db.empty() && !args.targets.empty())
    return refuse("search", Error{ErrorCode::bad_parameter, "give target files or --db, not both"});
  if (!args.db.empty()) return search_db(args, *method);
  if (args.targets.empty())
    return refuse("search", Error{ErrorCode::bad_parameter, "give target files or folders, or --db"});
  return search_files(args, *method);
}

}  // namespace topomatch::cli

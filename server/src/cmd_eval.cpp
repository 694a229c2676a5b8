// `topomatch eval`: retrieval quality of the methods on a labelled collection
// (issue 4; the paper's section 5 protocol with --protocol paper).
#include "cli_common.hpp"
#include "commands.hpp"
#include "eval_extract.hpp"
#include "eval_labels.hpp"
#include "eval_output.hpp"

#include "topomatch/api/json_descriptor.hpp"
#include "topomatch/api/json_match.hpp"
#include "topomatch/rank.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>

namespace topomatch::cli {

namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  fs::path dir;
  fs::path labels;
  std::string class_column = "class";
  std::vector<std::string> methods{"topo", "d2"};
  std::string protocol = "plain";
  MatchOptions match;
  DescriptorOptions descriptor;  ///< extraction thresholds; part of the cache key
  fs::path out = "eval-out";
  std::string cache;
  bool no_cache = false;
  std::string title;
  ReadOptions read;
  std::vector<std::string> variants;  ///< paper protocol: the variants used; empty = all seven
  unsigned jobs = 2;
};

fs::path default_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "topomatch" / "eval";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "topomatch" / "eval";
  return fs::temp_directory_path() / "topomatch-eval-cache";
}

struct Model {
  std::size_t source = 0;  ///< row of the labels file
  Variant variant = Variant::original;
  std::string label;
  const Features* features = nullptr;
};

/// Every model is a query against all others, itself left out.
MethodResult evaluate(const std::string& method, const std::vector<Model>& models, const MatchOptions& match) {
  std::vector<Signature> signatures;
  std::vector<D2Descriptor> histograms;
  for (const Model& m : models) {
    if (method == "topo") signatures.push_back(m.features->signature);
    else histograms.push_back(m.features->d2);
  }
  std::map<std::string, std::size_t> class_size;
  for (const Model& m : models) ++class_size[m.label];

  MethodResult result;
  result.method = method;
  std::vector<RetrievalMetrics> all;
  std::map<std::string, std::vector<RetrievalMetrics>> by_class, by_variant;
  std::map<std::string, std::pair<double, std::size_t>> self;
  std::pair<double, std::size_t> within{0.0, 0}, between{0.0, 0};
  RankOptions rank_options;
  rank_options.match = match;
  rank_options.k = 0;
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<bool[]> relevant(new bool[models.size()]);
  for (std::size_t q = 0; q < models.size(); ++q) {
    if (class_size[models[q].label] < 2) continue;
    const auto hits = method == "topo" ? rank(signatures[q], signatures, rank_options)
                                       : rank_d2(histograms[q], histograms, rank_options);
    std::size_t n = 0;
    for (const RankedHit& h : hits) {
      if (h.index == q) continue;
      const Model& other = models[h.index];
      relevant[n++] = other.label == models[q].label;
      if (other.source == models[q].source) {
        if (models[q].variant == Variant::original) {
          auto& [sum, count] = self[std::string(to_string(other.variant))];
          sum += h.score;
          ++count;
        }
      } else {
        auto& [sum, count] = other.label == models[q].label ? within : between;
        sum += h.score;
        ++count;
      }
    }
    const RetrievalMetrics m = query_metrics(std::span<const bool>(relevant.get(), n));
    all.push_back(m);
    by_class[models[q].label].push_back(m);
    by_variant[std::string(to_string(models[q].variant))].push_back(m);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.pair_us = models.empty() ? 0.0 : seconds * 1e6 / (static_cast<double>(models.size()) * static_cast<double>(models.size()));
  result.overall = mean_metrics(all);
  for (const auto& [label, ms] : by_class) result.per_class[label] = mean_metrics(ms);
  if (by_variant.size() > 1)
    for (const auto& [variant, ms] : by_variant) result.per_variant[variant] = mean_metrics(ms);
  for (const auto& [variant, sc] : self) result.self_similarity[variant] = sc.first / static_cast<double>(sc.second);
  if (within.second) result.within_class_similarity = within.first / static_cast<double>(within.second);
  if (between.second) result.between_class_similarity = between.first / static_cast<double>(between.second);
  return result;
}

bool write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

int run_eval(const EvalArgs& args) {
  for (const auto& m : args.methods) {
    if (m != "topo" && m != "d2") {
      std::cerr << "topomatch eval: bad_parameter: unknown method '" << m << "' (topo, d2)\n";
      return 1;
    }
  }
  auto rows = labeled_files(args.labels, args.dir, args.class_column);
  if (!rows) {
    std::cerr << "topomatch eval: " << to_string(rows.error().code) << ": " << rows.error().message << "\n";
    return 1;
  }
  if (rows->empty()) {
    std::cerr << "topomatch eval: parse_error: " << args.labels.string() << " names no files\n";
    return 1;
  }

  const bool paper = args.protocol == "paper";
  for (const auto& name : args.variants) {
    bool known = false;
    for (const Variant v : all_variants) known = known || (v != Variant::original && name == to_string(v));
    if (!known) {
      std::cerr << "topomatch eval: bad_parameter: unknown variant '" << name
                << "' (rotate_xy, rotate_yz, scale_xy, scale_yz, keep75, keep50, keep25)\n";
      return 1;
    }
  }
  auto wanted = [&](Variant v) {
    if (v == Variant::original) return true;
    if (!paper) return false;
    return args.variants.empty() || std::find(args.variants.begin(), args.variants.end(), to_string(v)) != args.variants.end();
  };
  std::vector<ExtractJob> jobs;
  std::vector<Model> models;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    for (const Variant v : all_variants) {
      if (!wanted(v)) continue;
      jobs.push_back(ExtractJob{(*rows)[r].file, v});
      models.push_back(Model{r, v, (*rows)[r].label, nullptr});
    }
  }

  ExtractOptions extract;
  extract.jobs = std::max(1u, args.jobs);
  extract.analyze.read = args.read;
  extract.analyze.descriptor = args.descriptor;
  if (!args.no_cache) extract.cache_dir = args.cache.empty() ? default_cache_dir() : fs::path(args.cache);
  extract.progress_label = "extracting";
  const auto extract_start = std::chrono::steady_clock::now();
  const auto features = extract_all(jobs, extract);
  const double extract_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - extract_start).count();

  // Refused models leave the collection (and say so); the rest is evaluated.
  std::vector<Model> kept;
  nlohmann::json skipped = nlohmann::json::array();
  std::size_t cached = 0;
  double extract_ms = 0.0, points = 0.0, maxima = 0.0, saddles = 0.0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!features[i]) {
      std::cerr << "topomatch eval: skipped " << refusal_line(jobs[i].file, features[i].error()) << " ("
                << to_string(jobs[i].variant) << ")\n";
      skipped.push_back({{"file", jobs[i].file.string()},
                         {"variant", std::string(to_string(jobs[i].variant))},
                         {"error", {{"code", std::string(to_string(features[i].error().code))},
                                    {"message", features[i].error().message}}}});
      continue;
    }
    Model m = models[i];
    m.features = &*features[i];
    kept.push_back(m);
    cached += m.features->cached ? 1 : 0;
    extract_ms += m.features->extract_ms;
    maxima += static_cast<double>(m.features->signature.maximum_count());
    saddles += static_cast<double>(m.features->signature.saddle_count());
  }
  const double n_kept = static_cast<double>(std::max<std::size_t>(1, kept.size()));
  points = (maxima + saddles) / n_kept;
  const std::size_t extracted = kept.size() - cached;
  std::cerr << "topomatch eval: " << kept.size() << " models (" << cached << " from the cache, " << extracted
            << " extracted in " << extract_s << " s), " << skipped.size() << " skipped\n";
  if (kept.size() < 2) {
    std::cerr << "topomatch eval: descriptor_failed: fewer than two usable models\n";
    return 1;
  }

  std::vector<MethodResult> results;
  for (const auto& method : args.methods) results.push_back(evaluate(method, kept, args.match));

  std::error_code ec;
  fs::create_directories(args.out, ec);
  std::map<std::string, std::size_t> classes;
  for (const Model& m : kept) ++classes[m.label];
  nlohmann::json j;
  j["dataset"] = {{"dir", args.dir.string()},       {"labels", args.labels.string()},
                  {"class_column", args.class_column}, {"protocol", args.protocol},
                  {"models", kept.size()},          {"files", rows->size()},
                  {"classes", classes},             {"skipped", skipped}};
  j["options"] = api::match_options_json(args.match);
  j["descriptor_options"] = args.descriptor;
  j["extraction"] = {{"models_extracted", extracted},
                     {"models_cached", cached},
                     {"mean_extract_ms", extracted ? extract_ms / static_cast<double>(extracted) : 0.0},
                     {"mean_points", points},
                     {"mean_maxima", maxima / n_kept},
                     {"mean_saddles", saddles / n_kept}};
  for (const auto& r : results) {
    auto m = api::retrieval_metrics_json(r.overall);
    m["pair_us"] = r.pair_us;
    auto& per_class = m["per_class"] = nlohmann::json::object();
    for (const auto& [label, cm] : r.per_class) {
      auto c = api::retrieval_metrics_json(cm);
      c.erase("pr");
      per_class[label] = c;
    }
    if (!r.per_variant.empty()) {
      auto& per_variant = m["per_variant"] = nlohmann::json::object();
      for (const auto& [variant, vm] : r.per_variant) {
        auto c = api::retrieval_metrics_json(vm);
        c.erase("pr");
        per_variant[variant] = c;
      }
      m["self_similarity"] = r.self_similarity;
    }
    m["within_class_similarity"] = r.within_class_similarity;
    m["between_class_similarity"] = r.between_class_similarity;
    j["methods"][r.method] = m;
  }
  const std::string title = (args.title.empty() ? args.labels.stem().string() : args.title) + " (" +
                            std::to_string(kept.size()) + " models, " + args.protocol + " protocol)";
  if (!write_text(args.out / "metrics.json", j.dump(2) + "\n") || !write_text(args.out / "metrics.csv", metrics_csv(results)) ||
      !write_text(args.out / "pr.svg", pr_svg(results, title))) {
    std::cerr << "topomatch eval: io_error: cannot write to " << args.out.string() << "\n";
    return 1;
  }
  std::cout << "method  nn     ft     st     e      dcg    map    p@r1\n";
  for (const auto& r : results) {
    const auto& m = r.overall;
    std::printf("%-6s  %.3f  %.3f  %.3f  %.3f  %.3f  %.3f  %.3f\n", r.method.c_str(), m.nn, m.ft, m.st, m.e, m.dcg,
                m.map, m.p_at_r1);
  }
  std::cout << std::flush;
  std::cerr << "topomatch eval: wrote " << (args.out / "metrics.json").string() << ", metrics.csv, pr.svg\n";
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "Retrieval quality of topomatch and D2 on a labelled collection");
  cmd->add_option("dir", args->dir, "Folder the labels' `file` paths are relative to")->required();
  cmd->add_option("--labels", args->labels, "CSV with a header: file,<class column>,...")->required();
  cmd->add_option("--class-column", args->class_column, "Column holding the class")->capture_default_str();
  cmd->add_option("--method", args->methods, "Methods to compare: topo, d2")->delimiter(',')->capture_default_str();
  cmd->add_option("--protocol", args->protocol, "plain: the files; paper: each file plus its 7 variants (section 5)")
      ->check(CLI::IsMember({"plain", "paper"}))
      ->capture_default_str();
  cmd->add_option("--variants", args->variants, "Paper protocol: only these variants (comma-separated; default all)")
      ->delimiter(',');
  add_match_options(*cmd, args->match);
  cmd->add_option("--out", args->out, "Folder for metrics.json, metrics.csv and pr.svg")->capture_default_str();
  cmd->add_option("--cache", args->cache, "Extraction cache folder (default $XDG_CACHE_HOME/topomatch/eval)");
  cmd->add_option("--title", args->title, "Title of pr.svg (default: the labels file's name)");
  cmd->add_flag("--no-cache", args->no_cache, "Extract everything, read and write no cache");
  cmd->add_option("--jobs", args->jobs, "Files extracted at the same time")->check(CLI::Range(1u, 256u))->capture_default_str();
  add_descriptor_options(*cmd, args->descriptor);
  add_read_options(*cmd, args->read);
  cmd->callback([args] { exit_code() = run_eval(*args); });
}

}  // namespace topomatch::cli

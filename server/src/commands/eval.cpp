#include "eval.hpp"

#include "app/progress.hpp"
#include "app/refuse.hpp"
#include "topomatch/base/read_file.hpp"
#include "topomatch/eval/report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

namespace topomatch::cli {
namespace {

namespace fs = std::filesystem;

fs::path default_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "topomatch" / "eval";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "topomatch" / "eval";
  return fs::temp_directory_path() / "topomatch-eval-cache";
}

/// The spectral constants another run measured (metrics.json's
/// methods.spectral.calibration).
Expected<SpectralCalibration> calibration_from(const fs::path& file) {
  auto text = read_file(file);
  if (!text) return std::unexpected(text.error());
  const auto j = nlohmann::json::parse(*text, nullptr, false);
  const auto* c = j.is_object() ? &j : nullptr;
  for (const char* key : {"methods", "spectral", "calibration"}) {
    if (!c || !c->is_object() || !c->contains(key)) {
      return make_error(ErrorCode::parse_error, "no methods.spectral.calibration in it (a metrics.json of topomatch eval)");
    }
    c = &(*c)[key];
  }
  SpectralCalibration out;
  try {
    const auto& m = c->at("medians");
    out.spectrum = m.at("spectrum").get<double>();
    out.shapedna = m.at("shapedna").get<double>();
    out.hks = m.at("hks").get<double>();
    if (m.contains("points")) out.points = m.at("points").get<double>();
    if (m.contains("shape")) out.shape = m.at("shape").get<double>();
    out.tau = c->at("tau").get<double>();
  } catch (const nlohmann::json::exception& e) {
    return make_error(ErrorCode::parse_error, std::string("spectral calibration: ") + e.what());
  }
  for (const double x : {out.spectrum, out.shapedna, out.hks, out.points, out.tau})
    if (!(x > 0.0) || !std::isfinite(x)) return make_error(ErrorCode::parse_error, "a spectral constant is not positive");
  return out;
}

/// Where the extraction cache is, how big, and how to clear it: it grows with
/// every new file, build and option, and nothing else says so.
std::string cache_summary(const fs::path& dir) {
  std::uintmax_t bytes = 0, files = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    bytes += it->file_size(ec);
    ++files;
  }
  char size[32];
  std::snprintf(size, sizeof size, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return "topomatch eval: cache " + dir.string() + ": " + std::to_string(files) + " files, " + size +
         " (clear it with rm -r, or run with --no-cache)";
}

}  // namespace

int run_eval(EvalArgs args) {
  eval::EvalSettings& settings = args.settings;
  if (!args.spectral_terms.empty()) {
    settings.spectral.weights = {};
    for (const auto& name : args.spectral_terms)
      for (std::size_t k = 0; k < eval::spectral_term_names.size(); ++k)
        if (name == eval::spectral_term_names[k]) settings.spectral.weights[k] = 1.0;
  }
  if (!args.calibration.empty()) {
    auto constants = calibration_from(args.calibration);
    if (!constants) return refuse(args.calibration, constants.error());
    settings.spectral.constants = *constants;
  }
  for (const auto& name : args.variants) {
    const auto variant = eval::variant_from_name(name);
    if (!variant || *variant == eval::Variant::original)
      return refuse("eval", Error{ErrorCode::bad_parameter, "unknown variant '" + name +
                                                                "' (rotate_xy, rotate_yz, scale_xy, scale_yz, keep75, keep50, keep25, scale3, remesh)"});
    settings.variants.push_back(*variant);
  }
  if (!args.no_cache) settings.features.cache_dir = args.cache.empty() ? default_cache_dir() : fs::path(args.cache);

  std::optional<Progress> progress;
  auto run = eval::run_evaluation(settings, [&](std::size_t done, std::size_t total) {
    if (!progress) progress.emplace("extracting", total);
    progress->advance();
    if (done == total) progress.reset();
  });
  progress.reset();
  if (!run) return refuse(run.error().code == ErrorCode::bad_parameter ? fs::path("eval") : settings.labels, run.error());
  for (const auto& s : run->skipped)
    warn(s.job.file, "skipped (" + std::string(to_string(s.job.variant)) + "): " + std::string(to_string(s.error.code)) +
                         ": " + s.error.message);
  const std::size_t extracted = run->models.size() - run->cached;
  const eval::SurfaceCounts surfaces = eval::surface_counts(*run);
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", run->extract_seconds);
  std::cerr << "topomatch eval: " << run->models.size() << " models (" << run->cached << " from the cache, "
            << extracted << " extracted in " << seconds << " s), " << run->skipped.size() << " skipped, "
            << surfaces.wrapped << " wrapped, " << surfaces.refined << " refined\n";
  if (settings.features.cache_dir) std::cerr << cache_summary(*settings.features.cache_dir) << "\n";
  if (run->results.empty())
    return refuse(settings.labels, Error{ErrorCode::descriptor_failed, "fewer than two usable models"});

  // A labels file named like every other one says nothing: then the data folder names the set.
  std::string set_name = settings.labels.stem().string();
  if (set_name == "labels" || set_name.empty())
    set_name = fs::absolute(settings.dir).lexically_normal().filename().string();
  if (set_name.empty()) set_name = fs::absolute(settings.dir).lexically_normal().parent_path().filename().string();
  const std::string title = (args.title.empty() ? set_name : args.title) + " (" +
                            std::to_string(run->models.size()) + " models, " +
                            (settings.paper_protocol ? "paper" : "plain") + " protocol)";
  if (auto written = eval::write_report(args.out, settings, *run, title); !written)
    return refuse(args.out, written.error());
  std::printf("%-9s %6s %6s %6s %6s %6s %6s %6s\n", "method", "nn", "ft", "st", "e", "dcg", "map", "p@r1");
  for (const auto& r : run->results) {
    const auto& m = r.overall;
    std::printf("%-9s %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f\n", r.method.c_str(), m.nn, m.ft, m.st, m.e, m.dcg,
                m.map, m.p_at_r1);
  }
  std::cout << std::flush;
  std::cerr << "topomatch eval: wrote " << (args.out / "metrics.json").string() << ", metrics.csv, pr.svg\n";
  return 0;
}

}  // namespace topomatch::cli

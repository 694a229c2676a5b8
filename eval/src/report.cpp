#include "topomatch/eval/report.hpp"

#include "topomatch/base/write_file.hpp"
#include "topomatch/model/descriptor.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <sstream>

namespace topomatch::eval {

namespace {

std::string fixed(double x, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

void csv_row(std::ostringstream& out, const std::string& method, const std::string& label, const RetrievalMetrics& m) {
  out << method << ',' << label;
  for (double x : {m.nn, m.ft, m.st, m.e, m.dcg, m.map, m.p_at_r1}) out << ',' << fixed(x);
  out << '\n';
}

}  // namespace

nlohmann::json retrieval_metrics_json(const RetrievalMetrics& m) {
  nlohmann::json j{{"nn", m.nn}, {"ft", m.ft}, {"st", m.st}, {"e", m.e},
                   {"dcg", m.dcg}, {"map", m.map}, {"p_at_r1", m.p_at_r1}};
  auto& pr = j["pr"] = nlohmann::json::array();
  for (std::size_t i = 0; i < pr_levels; ++i)
    pr.push_back({{"recall", static_cast<double>(i) / (pr_levels - 1)}, {"precision", m.precision[i]}});
  return j;
}

namespace {

nlohmann::json descriptor_options_json(const DescriptorOptions& o) {
  return {{"depth_first_check", o.depth_first_check},
          {"bands", o.bands},
          {"g_sum", o.g_sum == GSumMode::exact ? "exact" : "approximate"},
          {"min_branch_length", o.min_branch_length},
          {"min_branch_area", o.min_branch_area}};
}

}  // namespace

nlohmann::json metrics_json(const EvalSettings& settings, const EvalRun& run) {
  std::map<std::string, std::size_t> classes;
  for (const LabeledModel& m : run.models) ++classes[m.label];
  nlohmann::json skipped = nlohmann::json::array();
  for (const SkippedModel& s : run.skipped)
    skipped.push_back({{"file", s.job.file.string()},
                       {"variant", std::string(to_string(s.job.variant))},
                       {"error", {{"code", std::string(to_string(s.error.code))}, {"message", s.error.message}}}});
  double extract_ms = 0.0, maxima = 0.0, saddles = 0.0;
  for (const LabeledModel& m : run.models) {
    extract_ms += m.features->extract_ms;
    maxima += static_cast<double>(m.features->signature.maximum_count());
    saddles += static_cast<double>(m.features->signature.saddle_count());
  }
  const double n_kept = static_cast<double>(std::max<std::size_t>(1, run.models.size()));
  const std::size_t extracted = run.models.size() - run.cached;
  nlohmann::json j;
  j["dataset"] = {{"dir", settings.dir.string()},
                  {"labels", settings.labels.string()},
                  {"class_column", settings.class_column},
                  {"protocol", settings.paper_protocol ? "paper" : "plain"},
                  {"models", run.models.size()},
                  {"files", run.files},
                  {"classes", classes},
                  {"skipped", skipped}};
  j["options"] = {{"wt", settings.match.wt}, {"ws", settings.match.ws}};
  j["descriptor_options"] = descriptor_options_json(settings.features.analyze.descriptor);
  const SpectralOptions& so = settings.features.analyze.spectral;
  j["spectral_options"] = {{"coarse_vertices", so.coarse_vertices}, {"eigenpairs", so.eigenpairs},
                           {"point_radius", so.point_radius}};
  const SurfaceCounts surfaces = surface_counts(run);
  j["extraction"] = {{"models_extracted", extracted},
                     {"models_cached", run.cached},
                     {"models_wrapped", surfaces.wrapped},
                     {"models_refined", surfaces.refined},
                     {"mean_extract_ms", extracted ? extract_ms / static_cast<double>(extracted) : 0.0},
                     {"mean_points", (maxima + saddles) / n_kept},
                     {"mean_maxima", maxima / n_kept},
                     {"mean_saddles", saddles / n_kept}};
  j["methods"] = nlohmann::json::object();
  for (const auto& r : run.results) {
    auto m = retrieval_metrics_json(r.overall);
    m["pair_us"] = r.pair_us;
    auto& per_class = m["per_class"] = nlohmann::json::object();
    for (const auto& [label, cm] : r.per_class) {
      auto c = retrieval_metrics_json(cm);
      c.erase("pr");
      per_class[label] = c;
    }
    if (!r.per_variant.empty()) {
      auto& per_variant = m["per_variant"] = nlohmann::json::object();
      for (const auto& [variant, vm] : r.per_variant) {
        auto c = retrieval_metrics_json(vm);
        c.erase("pr");
        per_variant[variant] = c;
      }
      m["self_similarity"] = r.self_similarity;
    }
    m["within_class_similarity"] = r.within_class_similarity;
    m["between_class_similarity"] = r.between_class_similarity;
    if (r.calibration) {
      auto& c = m["calibration"] = {{"medians", r.calibration->medians}, {"pairs", r.calibration->pairs}};
      if (r.calibration->tau > 0.0) c["tau"] = r.calibration->tau;
    }
    if (r.ranked_with) {
      const SpectralCalibration& k = *r.ranked_with;
      nlohmann::json weights;
      for (std::size_t t = 0; t < r.weights.size(); ++t) weights[spectral_term_names[t]] = r.weights[t];
      m["ranked_with"] = {{"constants",
                           {{"spectrum", k.spectrum}, {"shapedna", k.shapedna}, {"hks", k.hks}, {"points", k.points}, {"shape", k.shape}}},
                          {"tau", k.tau},
                          {"weights", weights},
                          {"expand", r.expand}, {"shape", r.shape}, {"diffuse", r.diffuse},
                          {"queries", r.upload_queries ? "upload" : "stored"}};
    }
    j["methods"][r.method] = m;
  }
  return j;
}

std::string metrics_csv(const std::vector<MethodResult>& results) {
  std::ostringstream out;
  out << "method,class,nn,ft,st,e,dcg,map,p_at_r1\n";
  for (const auto& r : results) csv_row(out, r.method, "all", r.overall);
  for (const auto& r : results)
    for (const auto& [label, m] : r.per_class) csv_row(out, r.method, label, m);
  return out.str();
}

std::string pr_svg(const std::vector<MethodResult>& results, const std::string& title) {
  // Plot area of 500 x 400 px inside margins for the tick labels and titles;
  // the legend below the plot, one row per method, where no curve can pass.
  constexpr double left = 70, top = 50, width = 500, height = 400, row = 22;
  constexpr const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  // Each curve also has its own dashes and marker size, so that one lying on
  // another still shows through.
  constexpr const char* dashes[] = {"none", "7 4", "2 3", "10 3 2 3", "4 2"};
  constexpr double markers[] = {2.5, 3.5, 2.0, 3.0, 1.5};
  auto x_of = [&](double recall) { return left + recall * width; };
  auto y_of = [&](double precision) { return top + (1.0 - precision) * height; };
  const double legend_top = top + height + 58;
  const double total_height = legend_top + row * static_cast<double>(results.size()) + 12;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"" << total_height << "\" viewBox=\"0 0 640 "
    << total_height << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"640\" height=\"" << total_height << "\" fill=\"white\"/>\n"
    << "<text x=\"" << left + width / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">"
    << xml_escaped(title) << "</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    s << "<line x1=\"" << x_of(t) << "\" y1=\"" << top << "\" x2=\"" << x_of(t) << "\" y2=\"" << top + height
      << "\" stroke=\"#ddd\"/>\n"
      << "<line x1=\"" << left << "\" y1=\"" << y_of(t) << "\" x2=\"" << left + width << "\" y2=\"" << y_of(t)
      << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << x_of(t) << "\" y=\"" << top + height + 18 << "\" text-anchor=\"middle\">" << fixed(t, 1)
      << "</text>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << y_of(t) + 4 << "\" text-anchor=\"end\">" << fixed(t, 1)
      << "</text>\n";
  }
  // Axis titles written horizontally: a rotated one is dropped by some renderers.
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width << "\" height=\"" << height
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 38 << "\" text-anchor=\"middle\">Recall</text>\n"
    << "<text x=\"" << left - 8 << "\" y=\"" << top - 10 << "\" text-anchor=\"start\">Precision</text>\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const char* colour = colours[k % std::size(colours)];
    const char* dash = dashes[k % std::size(dashes)];
    const double marker = markers[k % std::size(markers)];
    const RetrievalMetrics& m = results[k].overall;
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" stroke-dasharray=\"" << dash
      << "\" points=\"";
    for (std::size_t i = 0; i < pr_levels; ++i)
      s << fixed(x_of(static_cast<double>(i) / (pr_levels - 1)), 1) << ',' << fixed(y_of(m.precision[i]), 1) << ' ';
    s << "\"/>\n";
    for (std::size_t i = 0; i < pr_levels; ++i)
      s << "<circle cx=\"" << fixed(x_of(static_cast<double>(i) / (pr_levels - 1)), 1) << "\" cy=\""
        << fixed(y_of(m.precision[i]), 1) << "\" r=\"" << marker << "\" fill=\"" << colour << "\"/>\n";
    const double ly = legend_top + row * static_cast<double>(k);
    s << "<line x1=\"" << left << "\" y1=\"" << ly << "\" x2=\"" << left + 40 << "\" y2=\"" << ly << "\" stroke=\""
      << colour << "\" stroke-width=\"3\" stroke-dasharray=\"" << dash << "\"/>\n"
      << "<text x=\"" << left + 50 << "\" y=\"" << ly + 4 << "\">" << xml_escaped(results[k].method) << " (NN "
      << fixed(m.nn, 3) << ", FT " << fixed(m.ft, 3) << ", mAP " << fixed(m.map, 3) << ", P@R1 " << fixed(m.p_at_r1, 3)
      << ")</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

Expected<void> write_report(const std::filesystem::path& out, const EvalSettings& settings, const EvalRun& run,
                            const std::string& title) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  // Names and paths are bytes, not necessarily UTF-8: replace, never throw.
  const std::string json =
      metrics_json(settings, run).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  for (const auto& [name, text] : {std::pair<const char*, std::string>{"metrics.json", json},
                                   {"metrics.csv", metrics_csv(run.results)},
                                   {"pr.svg", pr_svg(run.results, title)}}) {
    if (auto ok = write_file(out / name, text); !ok) return ok;
  }
  return {};
}

SurfaceCounts surface_counts(const EvalRun& run) {
  SurfaceCounts out;
  for (const LabeledModel& m : run.models) {
    out.wrapped += m.features->topo.mesh.wrapped_parts > 0 ? 1 : 0;
    out.refined += m.features->topo.mesh.refined_from > 0 ? 1 : 0;
  }
  return out;
}

}  // namespace topomatch::eval

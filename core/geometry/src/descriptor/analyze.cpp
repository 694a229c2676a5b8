// One parse, every stored feature: read_mesh, the descriptor of paper
// section 3 and the D2 baseline of section 5.1.
#include "topomatch/descriptor/analyze.hpp"

#include "topomatch/descriptor/describe_d2.hpp"
#include "topomatch/descriptor/describe.hpp"
#include "topomatch/descriptor/describe_spectral.hpp"
#include "topomatch/mesh/decimated.hpp"
#include "topomatch/mesh/remeshed.hpp"
#include "topomatch/mesh/transformed.hpp"
#include "topomatch/mesh/read_mesh.hpp"

#include "mesh_measure.hpp"
#include "topomatch/base/cpu_budget.hpp"
#include "topomatch/base/ms_since.hpp"

#include <cstdint>
#include <string>

namespace topomatch {

namespace {

/// The report's line on how the variant differs from the file as read.
std::string variant_note(const AnalyzeOptions& options, std::uint64_t vertices_read, std::uint64_t vertices_now) {
  std::string note = "variant of the file as read:";
  if (options.transform) note += " linear map applied;";
  if (options.keep_fraction < 1.0)
    note += " decimated from " + std::to_string(vertices_read) + " to " + std::to_string(vertices_now) + " vertices;";
  if (options.remesh_edge_factor != 0.0)
    note += " remeshed from " + std::to_string(vertices_read) + " to " + std::to_string(vertices_now) + " vertices;";
  note += " sizes, box and area are the variant's, input sizes and repairs the file's";
  return note;
}

Expected<Analysis> analysis_of(Expected<LoadedMesh> loaded, Clock::time_point start, const AnalyzeOptions& options,
                               const Execution& execution) {
  if (!loaded) return std::unexpected(loaded.error());
  const auto budget_left = [&](const char* stage) { return check_budget(execution.budget, stage); };
  if (auto ok = budget_left("reading"); !ok) return std::unexpected(ok.error());
  Analysis out;
  out.read_ms = ms_since(start);
  out.report = loaded->report;
  if (!(options.keep_fraction > 0.0 && options.keep_fraction <= 1.0))
    return make_error(ErrorCode::bad_parameter, "keep_fraction must be in (0, 1]");
  const bool variant = options.transform || options.keep_fraction < 1.0 || options.remesh_edge_factor != 0.0;
  if (options.transform) loaded->mesh = transformed(loaded->mesh, *options.transform);
  if (options.keep_fraction < 1.0) {
    auto fewer = decimated(loaded->mesh, options.keep_fraction);
    if (!fewer) return std::unexpected(fewer.error());
    loaded->mesh = std::move(*fewer);
  }
  if (options.remesh_edge_factor != 0.0) {
    auto other = remeshed(loaded->mesh, options.remesh_edge_factor);
    if (!other) return std::unexpected(other.error());
    loaded->mesh = std::move(*other);
  }
  if (variant) {
    // The descriptor is of the variant, so its sizes, box and area must be too;
    // what reading found (input sizes, repairs) stays that of the file.
    const std::uint64_t vertices_read = out.report.vertices;
    detail::measure(loaded->mesh, out.report);
    out.report.warnings.push_back(variant_note(options, vertices_read, out.report.vertices));
  }
  // Never refined past the reader's own simplification limit: a query
  // simplified to bound its cost stays as simplified.
  const bool may_refine =
      options.refine_below > 0 && (options.read.simplify_above == 0 || options.refine_vertices <= options.read.simplify_above);
  if (may_refine && loaded->mesh.number_of_vertices() < options.refine_below) {
    auto finer = refined(loaded->mesh, options.refine_vertices);
    if (!finer) return std::unexpected(finer.error());
    out.report.refined_from = loaded->mesh.number_of_vertices();
    loaded->mesh = std::move(*finer);
    detail::measure(loaded->mesh, out.report);
    if (auto ok = budget_left("refining"); !ok) return std::unexpected(ok.error());
  }
  const auto describe_start = Clock::now();
  auto topo = describe(loaded->mesh, out.report, options.descriptor, execution);
  if (!topo) return std::unexpected(topo.error());
  out.topo = std::move(*topo);
  out.describe_ms = ms_since(describe_start);
  if (options.with_spectral) {
    if (auto ok = budget_left("the topological points"); !ok) return std::unexpected(ok.error());
    const auto start_spectral = Clock::now();
    auto spectral = describe_spectral(loaded->mesh, out.topo, options.spectral);
    if (!spectral) return std::unexpected(spectral.error());
    out.spectral = std::move(*spectral);
    out.spectral_ms = ms_since(start_spectral);
  }
  if (options.with_shapedna) {
    if (auto ok = budget_left("the spectral descriptor"); !ok) return std::unexpected(ok.error());
    const auto start_shapedna = Clock::now();
    auto shapedna = describe_shapedna(loaded->mesh);
    if (!shapedna) return std::unexpected(shapedna.error());
    out.shapedna = std::move(*shapedna);
    out.shapedna_ms = ms_since(start_shapedna);
  }
  if (options.with_d2) {
    if (auto ok = budget_left("the descriptors before D2"); !ok) return std::unexpected(ok.error());
    const auto d2_start = Clock::now();
    auto d2 = describe_d2(loaded->mesh, options.d2);
    if (!d2) return std::unexpected(d2.error());
    out.d2 = std::move(*d2);
    out.d2_ms = ms_since(d2_start);
  }
  out.total_ms = ms_since(start);
  return out;
}

}  // namespace

AnalyzeOptions analyze_options_for(Method method, AnalyzeOptions options) {
  options.with_spectral = method == Method::spectral;
  options.with_shapedna = method == Method::shapedna;
  options.with_d2 = method == Method::d2;
  return options;
}

Expected<Analysis> analyze(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                           const AnalyzeOptions& options, const Execution& execution) {
  const auto start = Clock::now();
  ReadOptions read = options.read;
  if (!read.budget) read.budget = execution.budget;
  return analysis_of(read_mesh(bytes, format, read), start, options, execution);
}

Expected<Analysis> analyze_file(const std::filesystem::path& path, const AnalyzeOptions& options,
                                const Execution& execution) {
  const auto start = Clock::now();
  return analysis_of(read_mesh_file(path, options.read), start, options, execution);
}

}  // namespace topomatch

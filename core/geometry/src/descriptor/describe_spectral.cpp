#include "topomatch/descriptor/describe_spectral.hpp"

#include "topomatch/descriptor/light_field.hpp"
#include "topomatch/descriptor/shape_harmonics.hpp"

#include "topomatch/geodesic/dijkstra_distance.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/spectral/canonical_mesh.hpp"
#include "topomatch/spectral/laplace_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

namespace topomatch {
namespace {

constexpr double infinite = std::numeric_limits<double>::infinity();
/// Mollification of the eigensolve's lengths, as a fraction of the mean edge.
constexpr double mollify = 1e-4;
/// An eigenvalue of a copy with several components can come out at 0 past
/// the zero modes; its log must stay finite.
constexpr double smallest_eigenvalue = 1e-6;

/// log HKS(x, t) = log sum_k exp(-lambda_k t) phi_k(x)^2 at every vertex of
/// the copy, one column per time (vertex-major: [v * times + j]).
std::vector<double> log_hks(const LaplaceSpectrum& s, std::span<const double> times) {
  const std::size_t n = s.vertex_count, k = s.values.size(), m = times.size();
  std::vector<double> out(n * m, 0.0);
  std::vector<double> decay(k * m);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < m; ++j) decay[i * m + j] = std::exp(-s.values[i] * times[j]);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t v = 0; v < n; ++v) {
      const double phi = s.vector(i, v), sq = phi * phi;
      for (std::size_t j = 0; j < m; ++j) out[v * m + j] += decay[i * m + j] * sq;
    }
  }
  // The zero modes alone keep HKS positive; the floor only guards rounding.
  for (double& h : out) h = std::log(std::max(h, std::numeric_limits<double>::min()));
  return out;
}

/// The area-weighted quantiles at levels (q + 1/2) / count of `values`
/// (weights `mass`): linear between the cumulative shares of the sorted
/// values, the first value below the first share, the last above the last.
std::vector<float> weighted_quantiles(std::span<const double> values, std::span<const double> mass, std::size_t count) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return values[a] < values[b] || (values[a] == values[b] && a < b);
  });
  std::vector<double> share(order.size());
  double total = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) share[i] = total += mass[order[i]];
  for (double& c : share) c /= total;
  std::vector<float> out;
  out.reserve(count);
  std::size_t i = 0;
  for (std::size_t q = 0; q < count; ++q) {
    const double level = (static_cast<double>(q) + 0.5) / static_cast<double>(count);
    while (i < share.size() && share[i] < level) ++i;
    double v;
    if (i == 0) v = values[order[0]];
    else if (i == share.size()) v = values[order.back()];
    else {
      const double c0 = share[i - 1], c1 = share[i];
      const double w = c1 > c0 ? (level - c0) / (c1 - c0) : 1.0;
      v = values[order[i - 1]] + w * (values[order[i]] - values[order[i - 1]]);
    }
    out.push_back(static_cast<float>(v));
  }
  return out;
}

/// For each of hks_distribution_times, the hks_quantiles mass-weighted
/// quantiles of log HKS over the copy's vertices.
std::vector<float> hks_distribution(const LaplaceSpectrum& s) {
  const auto distribution = log_hks(s, hks_distribution_times);
  const std::size_t n = s.vertex_count, m = hks_distribution_times.size();
  std::vector<float> out;
  out.reserve(m * hks_quantiles);
  std::vector<double> column(n);
  for (std::size_t j = 0; j < m; ++j) {
    for (std::size_t v = 0; v < n; ++v) column[v] = distribution[v * m + j];
    const auto q = weighted_quantiles(column, s.mass, hks_quantiles);
    out.insert(out.end(), q.begin(), q.end());
  }
  return out;
}

/// Per vertex of the graph, the source (an index into `sources`) nearest to
/// it along edges.
std::vector<std::uint32_t> nearest_source(const MeshGraph& g, std::span<const std::uint32_t> sources) {
  std::vector<double> dist(g.vertex_count(), infinite);
  std::vector<std::uint32_t> owner(g.vertex_count(), 0);
  std::vector<DijkstraEntry> seeds;
  for (std::uint32_t s = 0; s < sources.size(); ++s) {
    dist[sources[s]] = 0.0;
    owner[sources[s]] = s;
    seeds.emplace_back(0.0, sources[s]);
  }
  edge_dijkstra(g, dist, seeds, admit_all, [&](std::uint32_t v, std::uint32_t u) { owner[u] = owner[v]; },
                ignore_settled);
  return owner;
}

/// The vertices within `radius` of `centre` along edges (the centre first).
std::vector<std::uint32_t> ball(const MeshGraph& g, std::uint32_t centre, double radius, std::vector<double>& dist,
                                std::vector<std::uint32_t>& touched) {
  for (const std::uint32_t v : touched) dist[v] = infinite;
  touched.clear();
  std::vector<std::uint32_t> inside;
  dist[centre] = 0.0;
  touched.push_back(centre);
  const DijkstraEntry seed{0.0, centre};
  edge_dijkstra(
      g, dist, std::span(&seed, 1), [&](std::uint32_t, double d) { return d < radius; },
      [&](std::uint32_t, std::uint32_t u) {
        if (dist[u] == infinite) touched.push_back(u);
      },
      [&](std::uint32_t v, double) { inside.push_back(v); });
  return inside;
}

Expected<SpectralDescriptor> spectral_of_collected(const Mesh& mesh, const Descriptor& topo, const SpectralOptions& options) {
  auto coarse = canonical_mesh(mesh, options.coarse_vertices);
  if (!coarse) return std::unexpected(coarse.error());
  SpectrumOptions spectrum_options;
  spectrum_options.eigenpairs = options.eigenpairs;
  spectrum_options.intrinsic.mollify = mollify;
  auto spectrum = laplace_spectrum(*coarse, spectrum_options);
  if (!spectrum) return std::unexpected(spectrum.error());

  // Signatures are compared eigenvalue by eigenvalue: a shorter spectrum
  // could be compared with nothing stored (and, stored, with no query).
  if (spectrum->nonzero().size() < options.eigenpairs)
    return make_error(ErrorCode::descriptor_failed,
                      "the mesh is too small for the spectral method: its " +
                          std::to_string(coarse->positions.size()) + " vertices give " +
                          std::to_string(spectrum->nonzero().size()) + " of the " + std::to_string(options.eigenpairs) +
                          " eigenvalues it compares (send a finer mesh, or use method=paper)");
  SpectralDescriptor out;
  out.options = options;
  out.coarse_vertices = static_cast<std::uint32_t>(coarse->positions.size());
  out.zero_modes = static_cast<std::uint32_t>(spectrum->zero_modes);
  for (const double lambda : spectrum->nonzero()) out.eigenvalues.push_back(static_cast<float>(std::max(lambda, smallest_eigenvalue)));

  out.hks_distribution = hks_distribution(*spectrum);

  // The affine copy's terms, where it has a volume to whiten by; a solve that
  // fails there leaves them out rather than the model.
  if (const auto affine = affine_normalised(*coarse, affine_vertices)) {
    SpectrumOptions affine_options = spectrum_options;
    affine_options.eigenpairs = affine_eigenpairs;
    if (const auto s = laplace_spectrum(*affine, affine_options); s && s->nonzero().size() == affine_eigenpairs) {
      for (const double lambda : s->nonzero())
        out.affine_eigenvalues.push_back(static_cast<float>(std::max(lambda, smallest_eigenvalue)));
      out.affine_hks_distribution = hks_distribution(*s);
    }
  }

  out.shape_harmonics = shape_harmonics(mesh);
  out.light_field = light_field(mesh);

  if (!topo.points.empty()) {
    const MeshGraph graph = mesh_graph(mesh);
    const auto at_points = log_hks(*spectrum, point_hks_times);
    const auto owner = nearest_source(graph, coarse->source);
    const double radius = options.point_radius * std::sqrt(graph.total_area);
    std::vector<double> dist(graph.vertex_count(), infinite);
    std::vector<std::uint32_t> touched;
    constexpr std::size_t t = point_hks_times.size();
    for (const TopoPoint& p : topo.points) {
      if (p.vertex >= graph.vertex_count())
        return make_error(ErrorCode::bad_parameter, "a topological point's vertex is outside the mesh");
      std::array<double, t> sum{};
      double weight = 0.0;
      for (const std::uint32_t v : ball(graph, p.vertex, radius, dist, touched)) {
        // The centre counts even where its area is negligible.
        const double w = graph.areas[v] + (v == p.vertex ? 1e-12 : 0.0);
        for (std::size_t j = 0; j < t; ++j) sum[j] += w * at_points[owner[v] * t + j];
        weight += w;
      }
      std::array<float, t> signature{};
      for (std::size_t j = 0; j < t; ++j) signature[j] = static_cast<float>(sum[j] / weight);
      out.point_hks.push_back(signature);
    }
  }
  return out;
}

}  // namespace

Expected<SpectralDescriptor> describe_spectral(const Mesh& mesh, const Descriptor& topo, const SpectralOptions& options) {
  if (options.eigenpairs < 30 || options.eigenpairs > 500)
    return make_error(ErrorCode::bad_parameter, "spectral eigenpairs must be in 30..500");
  if (options.coarse_vertices < 100) return make_error(ErrorCode::bad_parameter, "coarse_vertices must be at least 100");
  try {
    if (mesh.has_garbage()) {
      Mesh copy = mesh;
      copy.collect_garbage();
      return spectral_of_collected(copy, topo, options);
    }
    return spectral_of_collected(mesh, topo, options);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("spectral descriptor failed: ") + e.what());
  }
}

Expected<ShapeDnaDescriptor> describe_shapedna(const Mesh& mesh) {
  try {
    Mesh copy;
    const Mesh* collected = &mesh;
    if (mesh.has_garbage()) {
      copy = mesh;
      copy.collect_garbage();
      collected = &copy;
    }
    auto whole = canonical_mesh(*collected);
    if (!whole) return std::unexpected(whole.error());
    SpectrumOptions options;
    options.eigenpairs = ShapeDnaDescriptor::eigenvalue_count;
    options.intrinsic.mollify = mollify;
    options.intrinsic.delaunay = false;
    options.vectors = false;
    auto spectrum = laplace_spectrum(*whole, options);
    if (!spectrum) return std::unexpected(spectrum.error());
    ShapeDnaDescriptor out;
    for (const double lambda : spectrum->nonzero()) out.eigenvalues.push_back(static_cast<float>(lambda));
    return out;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("ShapeDNA failed: ") + e.what());
  }
}

}  // namespace topomatch

// Section 3: the descriptor of a mesh. Topological points from the LSD sweep
// started at a diameter end (3.1), then per point G_norm (3.2.1) and the
// curvature distribution V(t) (3.2.2). One shortest-path run per point plus
// the few of the min-G search; they are shared out over the worker threads.
#include "topomatch/descriptor/describe.hpp"

#include "topomatch/mesh/mesh.hpp"

#include "topomatch/descriptor/curvature_distribution.hpp"
#include "topomatch/geodesic/diameter.hpp"
#include "topomatch/geodesic/dijkstra_distance.hpp"
#include "topomatch/geodesic/geodesic_sum.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"
#include "topomatch/descriptor/topological_points.hpp"

#include "topomatch/base/cpu_budget.hpp"
#include "topomatch/base/ms_since.hpp"
#include "topomatch/base/run_on_threads.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace topomatch {

namespace {

/// Below about 20k vertices a distance field takes ~1 ms and a second thread
/// costs more than it saves (docs/method.md), so `0` means one thread there.
unsigned worker_count(unsigned requested, std::size_t vertices) {
  if (requested > 0) return requested;
  if (vertices < 20000) return 1;
  return std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

Expected<Descriptor> describe_collected(const Mesh& mesh, const MeshReport& report, const DescriptorOptions& options,
                                        const Execution& execution) {
  if (mesh.number_of_vertices() < 4 || mesh.number_of_faces() < 4) {
    return make_error(ErrorCode::descriptor_failed, "the mesh has fewer than 4 vertices or faces: no topological points");
  }
  if (options.bands < 1) return make_error(ErrorCode::bad_parameter, "bands must be at least 1");
  const auto t_total = Clock::now();
  Descriptor out;
  out.mesh = report;
  out.options = options;
  auto stage = [&](const char* name, Clock::time_point t0) { out.timings.push_back({name, ms_since(t0)}); };
  const auto budget_left = [&](const char* name) { return check_budget(execution.budget, name); };

  auto t0 = Clock::now();
  const MeshGraph graph = mesh_graph(mesh);
  const DijkstraDistance solver(graph);
  stage("graph", t0);
  if (auto ok = budget_left("graph"); !ok) return std::unexpected(ok.error());

  t0 = Clock::now();
  const std::vector<double> deficits = angle_deficits(graph);  // the sweep's apex placement reads them too
  const std::vector<double> curvature = normalized_curvature(deficits);
  stage("curvature", t0);
  if (auto ok = budget_left("curvature"); !ok) return std::unexpected(ok.error());

  t0 = Clock::now();
  Diameter dia = diameter(graph, solver);
  stage("diameter", t0);
  if (auto ok = budget_left("diameter"); !ok) return std::unexpected(ok.error());
  if (!(dia.length > 0.0) || dia.path.empty()) {
    return make_error(ErrorCode::descriptor_failed, "the mesh has no extent: every vertex is at distance 0");
  }
  out.diameter = dia.length;

  t0 = Clock::now();
  const BranchThresholds thresholds{options.min_branch_length * dia.length, options.min_branch_area * graph.total_area};
  const std::vector<CriticalPoint> critical =
      options.depth_first_check
          ? apex_placed(graph, dia.source_distances, dia.source,
                        topological_points(graph, dia.source_distances, dia.source, thresholds), deficits)
          : plain_lsd_points(graph, dia.source_distances);
  stage("sweep", t0);
  if (auto ok = budget_left("sweep"); !ok) return std::unexpected(ok.error());

  // Per point: one distance field gives both G(t) and V(t).
  t0 = Clock::now();
  const std::size_t n_points = critical.size();
  std::vector<double> g_of(n_points, 0.0);
  out.points.resize(n_points);
  std::optional<GSumRange> range;
  std::vector<double> point_distance_sum;  // per vertex: sum of distances to the points
  double search_ms = 0.0;
  const bool exact = options.g_sum == GSumMode::exact;
  const unsigned threads = worker_count(execution.threads, graph.vertex_count());
  {
    std::atomic<std::size_t> next{0};
    std::mutex merge;
    auto work = [&] {
      std::vector<double> scratch(graph.vertex_count());
      std::vector<double> sum(graph.vertex_count(), 0.0);
      for (std::size_t i; (i = next.fetch_add(1)) < n_points;) {
        // Points left undone once the budget is gone fail the call below.
        if (execution.budget && execution.budget->exceeded()) break;
        const std::uint32_t v = critical[i].vertex;
        std::span<const double> d;
        if (v == dia.source) {
          d = dia.source_distances;
        } else if (v == dia.target) {
          d = dia.target_distances;
        } else {
          solver.distances(v, scratch);
          d = scratch;
        }
        TopoPoint& p = out.points[i];
        p.kind = critical[i].kind;
        p.vertex = v;
        p.position = graph.positions[v];
        p.curvature = curvature_distribution(d, curvature, options.bands);
        g_of[i] = geodesic_sum(d, graph.areas);
        for (std::size_t q = 0; q < sum.size(); ++q) sum[q] += d[q];
      }
      const std::lock_guard lock(merge);
      if (point_distance_sum.empty()) {
        point_distance_sum = std::move(sum);
      } else {
        for (std::size_t q = 0; q < sum.size(); ++q) point_distance_sum[q] += sum[q];
      }
    };
    // The min-G search is sequential: one thread (the caller's when it is
    // alone) runs it, then helps with the points.
    const unsigned search_thread = threads > 1 ? 1 : 0;
    run_on_threads(threads, [&](unsigned t) {
      if (!exact && t == search_thread) {
        const auto ts = Clock::now();
        range = approximate_gsum_range(graph, solver, dia.path, {});
        search_ms = ms_since(ts);
      }
      work();
    });
  }
  stage("points", t0);
  if (auto ok = budget_left("points"); !ok) return std::unexpected(ok.error());
  if (exact) {
    t0 = Clock::now();
    range = exact_gsum_range(graph, solver, threads);
    stage("gsum_exact", t0);
    if (auto ok = budget_left("gsum_exact"); !ok) return std::unexpected(ok.error());
  } else {
    // Max G lies at protrusion tips, i.e. at topological points; a point may
    // also beat the path search for the minimum.
    for (std::size_t i = 0; i < n_points; ++i) {
      if (g_of[i] > range->g_max) range->g_max = g_of[i], range->argmax = critical[i].vertex;
      if (g_of[i] < range->g_min) range->g_min = g_of[i], range->argmin = critical[i].vertex;
    }
    // The centre of G can lie off the diameter path (a cat's belly under a
    // path along its back). The vertex nearest to all topological points on
    // average is a second guess that costs one more sum.
    if (!point_distance_sum.empty()) {
      const auto centre = static_cast<std::uint32_t>(
          std::min_element(point_distance_sum.begin(), point_distance_sum.end()) - point_distance_sum.begin());
      const auto tc = Clock::now();
      const double g = geodesic_sum(solver.distances(centre), graph.areas);
      ++range->evaluations;
      if (g < range->g_min) range->g_min = g, range->argmin = centre;
      search_ms += ms_since(tc);
    }
    out.timings.push_back({"gsum_search", search_ms});
  }
  out.g_min = range->g_min;
  out.g_max = range->g_max;
  out.g_evaluations = range->evaluations;
  for (std::size_t i = 0; i < n_points; ++i) out.points[i].g_norm = g_norm(g_of[i], *range);
  stage("total", t_total);
  return out;
}

}  // namespace

Expected<Descriptor> describe(const Mesh& mesh, const MeshReport& report, const DescriptorOptions& options,
                              const Execution& execution) {
  try {
    if (mesh.has_garbage()) {
      Mesh copy = mesh;
      copy.collect_garbage();
      return describe_collected(copy, report, options, execution);
    }
    return describe_collected(mesh, report, options, execution);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("descriptor extraction failed: ") + e.what());
  }
}

}  // namespace topomatch

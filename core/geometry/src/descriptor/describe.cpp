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

/// What the per-point pass leaves besides the points: G of each point, the
/// sum of distances from all points per vertex, and (approximate G-sum mode)
/// the range the min-G path search found, with its time.
struct PointFields {
  std::vector<double> g_of;
  std::vector<double> point_distance_sum;
  std::optional<GSumRange> range;
  double search_ms = 0.0;
};

/// Per topological point one distance field gives both G(t) and V(t); the
/// points are shared out over the threads, one of which first runs the
/// sequential min-G path search (approximate mode). Fills `points`.
PointFields point_fields(const MeshGraph& graph, const DijkstraDistance& solver, const Diameter& dia,
                         std::span<const CriticalPoint> critical, std::span<const double> curvature,
                         const DescriptorOptions& options, const Execution& execution, unsigned threads,
                         std::vector<TopoPoint>& points) {
  const std::size_t n_points = critical.size();
  PointFields out;
  out.g_of.assign(n_points, 0.0);
  points.resize(n_points);
  std::atomic<std::size_t> next{0};
  std::mutex merge;
  auto work = [&] {
    std::vector<double> scratch(graph.vertex_count());
    std::vector<double> sum(graph.vertex_count(), 0.0);
    for (std::size_t i; (i = next.fetch_add(1)) < n_points;) {
      // Points left undone once the budget is gone fail the caller's check.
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
      TopoPoint& p = points[i];
      p.kind = critical[i].kind;
      p.vertex = v;
      p.position = graph.positions[v];
      p.curvature = curvature_distribution(d, curvature, options.bands);
      out.g_of[i] = geodesic_sum(d, graph.areas);
      for (std::size_t q = 0; q < sum.size(); ++q) sum[q] += d[q];
    }
    const std::lock_guard lock(merge);
    if (out.point_distance_sum.empty()) {
      out.point_distance_sum = std::move(sum);
    } else {
      for (std::size_t q = 0; q < sum.size(); ++q) out.point_distance_sum[q] += sum[q];
    }
  };
  // The min-G search is sequential: one thread (the caller's when it is
  // alone) runs it, then helps with the points.
  const bool exact = options.g_sum == GSumMode::exact;
  const unsigned search_thread = threads > 1 ? 1 : 0;
  run_on_threads(threads, [&](unsigned t) {
    if (!exact && t == search_thread) {
      const auto ts = Clock::now();
      out.range = approximate_gsum_range(graph, solver, dia.path, {});
      out.search_ms = ms_since(ts);
    }
    work();
  });
  return out;
}

/// The path search's G range widened by what the points show: max G lies at
/// protrusion tips, i.e. at topological points, and a point may also beat
/// the search for the minimum. The centre of G can lie off the diameter path
/// (a cat's belly under a path along its back): the vertex nearest to all
/// topological points on average is a second guess that costs one more sum.
GSumRange widened_by_points(GSumRange range, const PointFields& fields, std::span<const CriticalPoint> critical,
                            const MeshGraph& graph, const DijkstraDistance& solver) {
  for (std::size_t i = 0; i < critical.size(); ++i) {
    const double g = fields.g_of[i];
    if (g > range.g_max) range.g_max = g, range.argmax = critical[i].vertex;
    if (g < range.g_min) range.g_min = g, range.argmin = critical[i].vertex;
  }
  const auto& sum = fields.point_distance_sum;
  if (!sum.empty()) {
    const auto centre = static_cast<std::uint32_t>(std::min_element(sum.begin(), sum.end()) - sum.begin());
    const double g = geodesic_sum(solver.distances(centre), graph.areas);
    ++range.evaluations;
    if (g < range.g_min) range.g_min = g, range.argmin = centre;
  }
  return range;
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

  t0 = Clock::now();
  const bool exact = options.g_sum == GSumMode::exact;
  const unsigned threads = worker_count(execution.threads, graph.vertex_count());
  PointFields fields = point_fields(graph, solver, dia, critical, curvature, options, execution, threads, out.points);
  stage("points", t0);
  if (auto ok = budget_left("points"); !ok) return std::unexpected(ok.error());
  std::optional<GSumRange> range;
  if (exact) {
    t0 = Clock::now();
    range = exact_gsum_range(graph, solver, threads);
    stage("gsum_exact", t0);
    if (auto ok = budget_left("gsum_exact"); !ok) return std::unexpected(ok.error());
  } else {
    const auto ts = Clock::now();
    range = widened_by_points(*fields.range, fields, critical, graph, solver);
    out.timings.push_back({"gsum_search", fields.search_ms + ms_since(ts)});
  }
  out.g_min = range->g_min;
  out.g_max = range->g_max;
  out.g_evaluations = range->evaluations;
  for (std::size_t i = 0; i < out.points.size(); ++i) out.points[i].g_norm = g_norm(fields.g_of[i], *range);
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

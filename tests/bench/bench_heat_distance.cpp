// Heat method against Dijkstra (issue 3, item 1): what each costs to build
// (the heat method factorizes two sparse systems; Dijkstra builds the edge
// graph) and per source, on generated creatures of 5k, 20k and 50k vertices;
// and how one shared heat solver serves two threads with one copy (queries
// serialized) or two. Accuracy is in tests/core/heat_distance_test.cpp.
#include "topomatch/geodesic_distance.hpp"
#include "topomatch/shapes.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace {

using namespace topomatch;

const Mesh& creature_mesh(std::size_t vertices) {
  static std::mutex mutex;
  static std::map<std::size_t, Mesh> cache;
  const std::lock_guard lock(mutex);
  auto it = cache.find(vertices);
  if (it == cache.end()) {
    auto s = generate_shape({.kind = ShapeKind::creature, .limbs = 6, .species = 0, .pose = 3, .target_vertices = vertices});
    if (!s) throw std::runtime_error(s.error().message);
    it = cache.emplace(vertices, std::move(s->mesh)).first;
  }
  return it->second;
}

const HeatDistance& heat_solver(std::size_t vertices, unsigned instances, bool intrinsic_delaunay = true) {
  static std::mutex mutex;
  static std::map<std::tuple<std::size_t, unsigned, bool>, HeatDistance> cache;
  const Mesh& mesh = creature_mesh(vertices);
  const std::lock_guard lock(mutex);
  const auto key = std::tuple{vertices, instances, intrinsic_delaunay};
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto h = heat_distance(mesh, {.intrinsic_delaunay = intrinsic_delaunay, .instances = instances});
    if (!h) throw std::runtime_error(h.error().message);
    it = cache.emplace(key, std::move(*h)).first;
  }
  return it->second;
}

std::size_t size_of(const benchmark::State& state) { return static_cast<std::size_t>(state.range(0)); }

void BM_build_dijkstra_graph(benchmark::State& state) {
  const Mesh& mesh = creature_mesh(size_of(state));
  for (auto _ : state) benchmark::DoNotOptimize(mesh_graph(mesh));
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}

void build_heat(benchmark::State& state, bool intrinsic_delaunay) {
  const Mesh& mesh = creature_mesh(size_of(state));
  for (auto _ : state) {
    auto h = heat_distance(mesh, {.intrinsic_delaunay = intrinsic_delaunay});
    if (!h) throw std::runtime_error(h.error().message);
    benchmark::DoNotOptimize(h);
  }
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}
void BM_build_heat_intrinsic(benchmark::State& state) { build_heat(state, true); }
void BM_build_heat_direct(benchmark::State& state) { build_heat(state, false); }

/// One distance field per iteration, the source walking over the mesh.
void query(benchmark::State& state, const DistanceSolver& solver) {
  std::vector<double> d(solver.vertex_count());
  const auto n = static_cast<std::uint32_t>(solver.vertex_count());
  std::uint32_t source = static_cast<std::uint32_t>(state.thread_index()) * 7919u % n;
  for (auto _ : state) {
    solver.distances(source, d);
    benchmark::DoNotOptimize(d.data());
    source = (source + 4099u) % n;
  }
  state.counters["vertices"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kAvgThreads);
}

void BM_query_dijkstra(benchmark::State& state) {
  const MeshGraph graph = mesh_graph(creature_mesh(size_of(state)));
  query(state, DijkstraDistance(graph));
}
void BM_query_heat(benchmark::State& state) { query(state, heat_solver(size_of(state), 1)); }
void BM_query_heat_direct(benchmark::State& state) { query(state, heat_solver(size_of(state), 1, false)); }
// Two threads on one solver: with one copy they take turns; with two they run
// side by side (at twice the build time and memory).
void BM_query_heat_2threads_1copy(benchmark::State& state) { query(state, heat_solver(size_of(state), 1)); }
void BM_query_heat_2threads_2copies(benchmark::State& state) { query(state, heat_solver(size_of(state), 2)); }

}  // namespace

BENCHMARK(BM_build_dijkstra_graph)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_build_heat_intrinsic)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_build_heat_direct)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_query_dijkstra)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_query_heat)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_query_heat_direct)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_query_heat_2threads_1copy)->Arg(5000)->Arg(50000)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_query_heat_2threads_2copies)->Arg(5000)->Arg(50000)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

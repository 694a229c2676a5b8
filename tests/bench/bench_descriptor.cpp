// Descriptor extraction speed: generated creatures at 5k..100k
// vertices and real TOSCA meshes, one thread and two. Targets on one core:
// the topological points at 5k vertices in 50 ms, 50k in 0.5 s; the default
// (spectral) method, points included, at 5k in 60 ms and 50k in 1 s. Each
// stage's mean share is reported as a counter (ms), so the table shows where
// the time goes.
#include "topomatch/descriptor/describe.hpp"
#include "topomatch/descriptor/describe_spectral.hpp"
#include "topomatch/descriptor/light_field.hpp"
#include "topomatch/descriptor/shape_harmonics.hpp"
#include "topomatch/spectral/canonical_mesh.hpp"
#include "topomatch/spectral/laplace_spectrum.hpp"
#include "topomatch/mesh/read_mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using namespace topomatch;

/// ../shared/data or $TOPOMATCH_SHARED_DATA (test_support's helper would pull
/// Catch2's main into a benchmark).
std::optional<std::filesystem::path> shared_data() {
  const char* env = std::getenv("TOPOMATCH_SHARED_DATA");
  std::filesystem::path dir = env ? env : TOPOMATCH_SHARED_DATA;
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

const Mesh& creature_mesh(std::size_t vertices) {
  static std::map<std::size_t, Mesh> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) {
    ShapeOptions o;
    o.kind = ShapeKind::creature;
    o.limbs = 6;
    o.species = 0;
    o.pose = 3;
    o.target_vertices = vertices;
    auto s = generate_shape(o);
    if (!s) throw std::runtime_error(s.error().message);
    it = cache.emplace(vertices, std::move(s->mesh)).first;
  }
  return it->second;
}

void run(benchmark::State& state, const Mesh& mesh, unsigned threads, bool plain = false) {
  DescriptorOptions o;
  o.depth_first_check = !plain;
  std::map<std::string, double> stage_ms;
  std::size_t points = 0;
  for (auto _ : state) {
    auto d = describe(mesh, MeshReport{}, o, Execution{threads});
    if (!d) throw std::runtime_error(d.error().message);
    for (const auto& t : d->timings) stage_ms[t.stage] += t.ms;
    points = d->points.size();
  }
  for (const auto& [stage, ms] : stage_ms) state.counters[stage + "_ms"] = ms / static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(points);
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}

void BM_describe_creature_1thread(benchmark::State& state) { run(state, creature_mesh(static_cast<std::size_t>(state.range(0))), 1); }
void BM_describe_creature_2threads(benchmark::State& state) { run(state, creature_mesh(static_cast<std::size_t>(state.range(0))), 2); }
void BM_describe_creature_plain_lsd(benchmark::State& state) {
  run(state, creature_mesh(static_cast<std::size_t>(state.range(0))), 2, true);
}

void BM_describe_tosca(benchmark::State& state, const char* file, unsigned threads) {
  const auto dir = shared_data();
  if (!dir) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  static std::map<std::string, Mesh> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    auto loaded = read_mesh_file(*dir / "tosca_r5k" / file);
    if (!loaded) throw std::runtime_error(loaded.error().message);
    it = cache.emplace(file, std::move(loaded->mesh)).first;
  }
  run(state, it->second, threads);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// The default method's whole extraction on one thread: the topological
/// points, then the spectral descriptor; counters split the spectral part
/// into the canonical simplified copy, the eigensolve, the affine copy with
/// its eigensolve, and the signatures.
void BM_default_method_1thread(benchmark::State& state) {
  const Mesh& mesh = creature_mesh(static_cast<std::size_t>(state.range(0)));
  const SpectralOptions options;
  double points_ms = 0, copy_ms = 0, eigen_ms = 0, affine_ms = 0, spectral_ms = 0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    auto topo = describe(mesh, MeshReport{}, DescriptorOptions{}, Execution{1});
    if (!topo) throw std::runtime_error(topo.error().message);
    points_ms += ms_since(start);
    start = std::chrono::steady_clock::now();
    auto d = describe_spectral(mesh, *topo, options);
    if (!d) throw std::runtime_error(d.error().message);
    spectral_ms += ms_since(start);
    // The same two inner stages again, outside the timed loop's total.
    state.PauseTiming();
    start = std::chrono::steady_clock::now();
    auto copy = canonical_mesh(mesh, options.coarse_vertices);
    copy_ms += ms_since(start);
    start = std::chrono::steady_clock::now();
    SpectrumOptions so;
    so.eigenpairs = options.eigenpairs;
    so.intrinsic.mollify = 1e-4;
    auto spectrum = laplace_spectrum(*copy, so);
    if (!spectrum) throw std::runtime_error(spectrum.error().message);
    eigen_ms += ms_since(start);
    start = std::chrono::steady_clock::now();
    auto affine = affine_normalised(*copy, affine_vertices);
    if (!affine) throw std::runtime_error("the creature has no affine copy");
    so.eigenpairs = affine_eigenpairs;
    auto affine_spectrum = laplace_spectrum(*affine, so);
    if (!affine_spectrum) throw std::runtime_error(affine_spectrum.error().message);
    affine_ms += ms_since(start);
    state.ResumeTiming();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["points_ms"] = points_ms / n;
  state.counters["spectral_ms"] = spectral_ms / n;
  state.counters["copy_ms"] = copy_ms / n;
  state.counters["eigensolve_ms"] = eigen_ms / n;
  state.counters["affine_ms"] = affine_ms / n;
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}

/// The ShapeDNA baseline: 30 eigenvalues of the whole mesh.
void BM_shapedna(benchmark::State& state) {
  const Mesh& mesh = creature_mesh(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto d = describe_shapedna(mesh);
    if (!d) throw std::runtime_error(d.error().message);
    benchmark::DoNotOptimize(d->eigenvalues.data());
  }
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}

/// The spectral method's shape term alone (part of spectral_ms above): the
/// grid, its distance transform and 16 spheres' harmonics.
void BM_shape_harmonics(benchmark::State& state) {
  const Mesh& mesh = creature_mesh(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto h = shape_harmonics(mesh);
    if (h.size() != shape_harmonic_floats) throw std::runtime_error("no shape term");
    benchmark::DoNotOptimize(h.data());
  }
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}

BENCHMARK(BM_shape_harmonics)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

/// Its light field (also part of spectral_ms): 10 silhouettes and their moments.
void BM_light_field(benchmark::State& state) {
  const Mesh& mesh = creature_mesh(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto f = light_field(mesh);
    if (f.size() != light_field_floats) throw std::runtime_error("no light field");
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["vertices"] = static_cast<double>(mesh.number_of_vertices());
}
BENCHMARK(BM_light_field)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_default_method_1thread)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_shapedna)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_describe_creature_1thread)->Arg(5000)->Arg(20000)->Arg(50000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_describe_creature_2threads)->Arg(5000)->Arg(20000)->Arg(50000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_describe_creature_plain_lsd)->Arg(5000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_describe_tosca, cat0_1thread, "cat0.off", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_describe_tosca, david0_1thread, "david0.off", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_describe_tosca, david0_2threads, "david0.off", 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

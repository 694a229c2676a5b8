// Mesh input speed: the server reads every upload, so reading and
// repairing a 5k-vertex OFF should take a few ms. Parsing alone is measured
// too (a binary and an ASCII format), to show where the time goes.
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/mesh/read_mesh.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

using namespace topomatch;

std::optional<std::filesystem::path> shared_data() {
  const char* env = std::getenv("TOPOMATCH_SHARED_DATA");
  std::filesystem::path dir = env ? env : TOPOMATCH_SHARED_DATA;
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

/// A real TOSCA mesh when the data is there, else a 5k-vertex UV sphere.
std::string off_bytes() {
  if (const auto data = shared_data()) {
    std::ifstream in(*data / "tosca_r5k" / "cat0.off", std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  Mesh mesh;
  std::vector<VertexIndex> v;
  const int rings = 50, segments = 100;
  const auto north = mesh.add_vertex({0, 0, 1});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double t = 3.141592653589793 * r / rings, p = 6.283185307179586 * s / segments;
      v.push_back(mesh.add_vertex({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)}));
    }
  const auto south = mesh.add_vertex({0, 0, -1});
  const auto at = [&](int r, int s) { return v[static_cast<std::size_t>((r - 1) * segments + s % segments)]; };
  for (int s = 0; s < segments; ++s) {
    mesh.add_face(north, at(1, s), at(1, s + 1));
    mesh.add_face(south, at(rings - 1, s + 1), at(rings - 1, s));
    for (int r = 1; r + 1 < rings; ++r) {
      mesh.add_face(at(r, s), at(r + 1, s), at(r + 1, s + 1));
      mesh.add_face(at(r, s), at(r + 1, s + 1), at(r, s + 1));
    }
  }
  return mesh_bytes(mesh, MeshFormat::off);
}

void read_bytes(benchmark::State& state, const std::string& bytes) {
  const auto span = std::as_bytes(std::span(bytes.data(), bytes.size()));
  for (auto _ : state) {
    auto result = read_mesh(span, std::nullopt);
    if (!result) throw std::runtime_error(result.error().message);
    benchmark::DoNotOptimize(result->report.area);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}

void BM_read_off_5k(benchmark::State& state) { read_bytes(state, off_bytes()); }

void BM_read_format_5k(benchmark::State& state, MeshFormat format, bool binary) {
  static const std::string off = off_bytes();
  const auto loaded = read_mesh(std::as_bytes(std::span(off.data(), off.size())), MeshFormat::off);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  read_bytes(state, mesh_bytes(loaded->mesh, format, binary));
}

/// A soup of `parts` overlapping UV spheres in a row, `triangles` triangles
/// in all, as OFF: no two parts share a vertex, so the reader wraps them.
std::string soup_of_parts(int parts, int triangles) {
  const int per_part = triangles / parts;
  const int segments = std::max(6, static_cast<int>(std::sqrt(per_part / 2.0)));
  const int rings = std::max(3, per_part / (2 * segments));
  std::ostringstream points, faces;
  std::size_t vertices = 0, face_count = 0;
  for (int part = 0; part < parts; ++part) {
    const double cx = 0.45 * part;
    const std::size_t base = vertices;
    points << cx << " 0 0.3\n" << cx << " 0 -0.3\n";
    vertices += 2;
    for (int r = 1; r < rings; ++r)
      for (int k = 0; k < segments; ++k) {
        const double t = 3.141592653589793 * r / rings, p = 6.283185307179586 * k / segments;
        points << cx + 0.3 * std::sin(t) * std::cos(p) << ' ' << 0.3 * std::sin(t) * std::sin(p) << ' '
               << 0.3 * std::cos(t) << '\n';
        ++vertices;
      }
    const auto at = [&](int r, int k) { return base + 2 + static_cast<std::size_t>((r - 1) * segments + k % segments); };
    for (int k = 0; k < segments; ++k) {
      faces << "3 " << base << ' ' << at(1, k) << ' ' << at(1, k + 1) << '\n';
      faces << "3 " << base + 1 << ' ' << at(rings - 1, k + 1) << ' ' << at(rings - 1, k) << '\n';
      face_count += 2;
      for (int r = 1; r + 1 < rings; ++r) {
        faces << "3 " << at(r, k) << ' ' << at(r + 1, k) << ' ' << at(r + 1, k + 1) << '\n';
        faces << "3 " << at(r, k) << ' ' << at(r + 1, k + 1) << ' ' << at(r, k + 1) << '\n';
        face_count += 2;
      }
    }
  }
  return "OFF\n" + std::to_string(vertices) + ' ' + std::to_string(face_count) + " 0\n" + points.str() + faces.str();
}

/// Everything an upload of a soup costs: reading, the wrap, every
/// descriptor (the default method's and the baselines'), one thread.
void BM_analyze_soup_of_20_parts(benchmark::State& state) {
  const std::string off = soup_of_parts(20, static_cast<int>(state.range(0)));
  const auto span = std::as_bytes(std::span(off.data(), off.size()));
  Execution one;
  one.threads = 1;
  for (auto _ : state) {
    auto a = analyze(span, MeshFormat::off, {}, one);
    if (!a) throw std::runtime_error(a.error().message);
    if (a->report.wrapped_parts != 20) throw std::runtime_error("the soup was not wrapped");
    benchmark::DoNotOptimize(a->topo.points.size());
  }
}

}  // namespace

BENCHMARK(BM_analyze_soup_of_20_parts)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_off_5k)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_format_5k, obj, MeshFormat::obj, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_format_5k, ply_binary, MeshFormat::ply, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_format_5k, stl_binary, MeshFormat::stl, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_read_format_5k, stl_ascii, MeshFormat::stl, false)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

// The geodesic distance g(p, q) of sections 3.1 and 3.2 by the heat method
// (Crane, Weischedel & Wardetzky 2013) instead of edge-graph Dijkstra: issue 3,
// item 1. CGAL's Heat_method_3 does the numerics; this file adapts it to
// DistanceSolver (vertex numbering, components, clamping, threads, errors).
#include "topomatch/geodesic_distance.hpp"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Eigen_sparse_matrix.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/exceptions.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>

namespace topomatch {

namespace {

constexpr std::uint32_t no_vertex = std::numeric_limits<std::uint32_t>::max();

/// Writable property map over a caller's buffer, indexed by Surface_mesh index.
struct BufferDistanceMap {
  using key_type = VertexIndex;
  using value_type = double;
  using reference = double;
  using category = boost::writable_property_map_tag;
  double* data;
  friend void put(const BufferDistanceMap& map, VertexIndex v, double d) { map.data[v.idx()] = d; }
};

/// One CGAL solver over its own copy of the (face-only) mesh. CGAL's object
/// keeps the current source set and the intermediate fields of the last query
/// in members, so a query mutates it: one query at a time per Engine.
class Engine {
public:
  virtual ~Engine() = default;
  /// Distances from `source` (a compact index) into `out` (compact vertex count).
  virtual void solve(std::uint32_t source, std::span<double> out) = 0;
};

// SimplicialLDLT is what CGAL picks by default with Eigen; named here so that
// the choice does not depend on CGAL_EIGEN3_ENABLED reaching every header.
using Solver = CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<CGAL::Eigen_sparse_matrix<double>::EigenType>>;

template <class Mode>
class CgalEngine final : public Engine {
public:
  explicit CgalEngine(const Mesh& mesh) : mesh_(mesh), heat_(mesh_) {}
  void solve(std::uint32_t source, std::span<double> out) override {
    heat_.clear_sources();
    heat_.add_source(VertexIndex(source));
    heat_.estimate_geodesic_distances(BufferDistanceMap{out.data()});
  }

private:
  Mesh mesh_;  // CGAL keeps a reference to it; declared first, so built first
  CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, Mode, CGAL::Default, Solver> heat_;
};

std::unique_ptr<Engine> make_engine(const Mesh& mesh, bool intrinsic_delaunay) {
  if (intrinsic_delaunay) return std::make_unique<CgalEngine<CGAL::Heat_method_3::Intrinsic_Delaunay>>(mesh);
  return std::make_unique<CgalEngine<CGAL::Heat_method_3::Direct>>(mesh);
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

bool has_zero_area_face(const Mesh& mesh) {
  for (FaceIndex f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const Vector3 n = CGAL::cross_product(mesh.point(mesh.target(h)) - mesh.point(mesh.source(h)),
                                          mesh.point(mesh.target(mesh.next(h))) - mesh.point(mesh.source(h)));
    if (n.squared_length() == 0.0) return true;
  }
  return false;
}

}  // namespace

struct HeatDistance::State {
  std::size_t vertex_count = 0;
  std::vector<std::uint32_t> compact;    ///< per vertex: its index in the engines' mesh, or no_vertex when isolated
  std::vector<std::uint32_t> component;  ///< per vertex: a label shared by exactly its connected component
  bool has_isolated = false;             ///< some vertex has no face, so compact is not the identity
  std::size_t engine_vertex_count = 0;   ///< vertices of the engines' mesh
  std::vector<std::unique_ptr<Engine>> engines;
  std::mutex mutex;
  std::condition_variable released;
  std::vector<Engine*> idle;  ///< engines no query holds; guarded by mutex
};

HeatDistance::HeatDistance(std::unique_ptr<State> state) noexcept : state_(std::move(state)) {}
HeatDistance::HeatDistance(HeatDistance&&) noexcept = default;
HeatDistance& HeatDistance::operator=(HeatDistance&&) noexcept = default;
HeatDistance::~HeatDistance() = default;

std::size_t HeatDistance::vertex_count() const noexcept { return state_->vertex_count; }

void HeatDistance::distances(std::uint32_t source, std::span<double> out) const {
  State& s = *state_;
  assert(out.size() == s.vertex_count);
  assert(source < s.vertex_count);
  std::fill(out.begin(), out.end(), unreachable);
  out[source] = 0.0;
  const std::uint32_t compact_source = s.compact[source];
  if (compact_source == no_vertex) return;  // an isolated vertex reaches nothing

  Engine* engine = nullptr;
  {
    std::unique_lock lock(s.mutex);
    s.released.wait(lock, [&] { return !s.idle.empty(); });
    engine = s.idle.back();
    s.idle.pop_back();
  }
  struct Release {
    State& s;
    Engine* e;
    ~Release() {
      {
        const std::lock_guard lock(s.mutex);
        s.idle.push_back(e);
      }
      s.released.notify_one();
    }
  } release{s, engine};

  // Without isolated vertices the numbering is the identity: solve in place.
  std::vector<double> field;
  std::span<double> target = out;
  if (s.has_isolated) {
    field.assign(s.engine_vertex_count, 0.0);
    target = field;
  }
  engine->solve(compact_source, target);

  const std::uint32_t label = s.component[source];
  for (std::size_t v = 0; v < s.vertex_count; ++v) {
    if (v == source) continue;
    const std::uint32_t c = s.compact[v];
    if (c == no_vertex || s.component[v] != label) {
      out[v] = unreachable;
      continue;
    }
    const double d = s.has_isolated ? field[c] : out[v];
    // CGAL returns |phi - phi(source)|, so < 0 cannot happen; NaN could only
    // come from a degenerate face that construction let through.
    out[v] = std::isfinite(d) ? std::max(d, 0.0) : unreachable;
  }
}

Expected<HeatDistance> heat_distance(const Mesh& mesh, const HeatOptions& options) {
  assert(!mesh.has_garbage());
  if (options.instances == 0) return make_error(ErrorCode::bad_parameter, "heat method: instances must be at least 1");
  if (mesh.number_of_faces() == 0) return make_error(ErrorCode::descriptor_failed, "heat method: the mesh has no face");
  if (!options.intrinsic_delaunay && has_zero_area_face(mesh)) {
    return make_error(ErrorCode::descriptor_failed,
                      "heat method: a face has zero area (the direct cotan Laplacian needs none; use intrinsic_delaunay)");
  }
  try {
    auto state = std::make_unique<HeatDistance::State>();
    const std::size_t n = mesh.number_of_vertices();
    state->vertex_count = n;

    // CGAL's Laplacian has an empty row for a vertex without faces, which
    // would make the factorization fail: the engines see only face vertices.
    const bool isolated = std::any_of(mesh.vertices().begin(), mesh.vertices().end(),
                                      [&](VertexIndex v) { return mesh.is_isolated(v); });
    state->compact.resize(n);
    std::iota(state->compact.begin(), state->compact.end(), 0u);
    Mesh faces_only;
    if (isolated) {
      for (VertexIndex v : mesh.vertices()) {
        state->compact[v.idx()] = mesh.is_isolated(v) ? no_vertex : faces_only.add_vertex(mesh.point(v)).idx();
      }
      for (FaceIndex f : mesh.faces()) {
        std::vector<VertexIndex> corners;
        for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) corners.emplace_back(state->compact[v.idx()]);
        if (faces_only.add_face(corners) == Mesh::null_face()) {
          return make_error(ErrorCode::internal_error, "heat method: a face could not be copied");
        }
      }
    }
    const Mesh& solved = isolated ? faces_only : mesh;
    state->has_isolated = isolated;
    state->engine_vertex_count = solved.number_of_vertices();

    // Components by union-find over face corners: the diffusion on one
    // component says nothing about another, whose |phi - phi(source)| is noise.
    state->component.resize(n);
    std::iota(state->component.begin(), state->component.end(), 0u);
    for (FaceIndex f : mesh.faces()) {
      const auto h = mesh.halfedge(f);
      const std::uint32_t a = find_root(state->component, mesh.source(h).idx());
      for (VertexIndex v : CGAL::vertices_around_face(h, mesh)) {
        const std::uint32_t b = find_root(state->component, v.idx());
        if (b != a) state->component[b] = a;
      }
    }
    for (std::uint32_t v = 0; v < n; ++v) state->component[v] = find_root(state->component, v);

    // Copies are independent: build them side by side (each reads `solved` only).
    state->engines.resize(options.instances);
    std::vector<std::exception_ptr> failed(options.instances);
    {
      std::vector<std::jthread> builders;
      for (unsigned i = 1; i < options.instances; ++i) {
        builders.emplace_back([&, i] {
          try {
            state->engines[i] = make_engine(solved, options.intrinsic_delaunay);
          } catch (...) {
            failed[i] = std::current_exception();
          }
        });
      }
      state->engines[0] = make_engine(solved, options.intrinsic_delaunay);
    }
    for (const auto& e : failed) {
      if (e) std::rethrow_exception(e);
    }
    for (const auto& e : state->engines) state->idle.push_back(e.get());
    HeatDistance solver(std::move(state));

    // CGAL reports a failed factorization by throwing; a NaN field (from a
    // degeneracy the checks above missed) it does not, so probe once.
    std::vector<double> field(solved.number_of_vertices());
    solver.state_->engines.front()->solve(0, field);
    if (!std::all_of(field.begin(), field.end(), [](double d) { return std::isfinite(d); })) {
      return make_error(ErrorCode::descriptor_failed, "heat method: the distance field is not finite (degenerate mesh)");
    }
    return solver;
  } catch (const CGAL::Failure_exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("heat method: CGAL failed: ") + e.what());
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::descriptor_failed, "heat method: out of memory");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("heat method: ") + e.what());
  }
}

}  // namespace topomatch

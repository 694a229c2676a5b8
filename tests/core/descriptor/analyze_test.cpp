#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/shapes/write_generated_shape.hpp"

#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <numeric>
#include <string>

using namespace topomatch;

TEST_CASE("analyze_file reads, describes and samples D2 in one call", "[core][analyze]") {
  topomatch::testing::TempDir dir;
  ShapeOptions shape;
  shape.kind = ShapeKind::creature;
  shape.target_vertices = 900;
  REQUIRE(write_generated_shape(shape, dir / "c.off"));

  const auto a = analyze_file(dir / "c.off");
  REQUIRE(a);
  REQUIRE(a->report.vertices > 700);
  REQUIRE(a->topo.mesh.vertices == a->report.vertices);
  REQUIRE(a->topo.count(PointKind::maximum) >= 2);
  REQUIRE(a->d2);
  REQUIRE(a->d2->histogram.size() == 64);
  REQUIRE(std::accumulate(a->d2->histogram.begin(), a->d2->histogram.end(), 0.0) == Approx(1.0).epsilon(1e-4));
  // A clock reading, not a speed: a fast read of a small mesh may round to 0.
  REQUIRE(a->read_ms >= 0.0);
  REQUIRE(a->total_ms >= a->read_ms + a->describe_ms);

  // The bytes path gives the same descriptor as the file path.
  const std::string bytes = topomatch::testing::read_file(dir / "c.off");
  AnalyzeOptions no_d2;
  no_d2.with_d2 = false;
  const auto b = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), MeshFormat::off, no_d2);
  REQUIRE(b);
  REQUIRE_FALSE(b->d2);
  REQUIRE(b->d2_ms == 0.0);
  REQUIRE(b->topo.points.size() == a->topo.points.size());
  for (std::size_t i = 0; i < a->topo.points.size(); ++i) REQUIRE(b->topo.points[i].g_norm == a->topo.points[i].g_norm);
}

TEST_CASE("analyze applies the protocol's variants and refuses bad ones", "[core][analyze]") {
  topomatch::testing::TempDir dir;
  ShapeOptions shape;
  shape.kind = ShapeKind::ellipsoid;
  shape.target_vertices = 800;
  REQUIRE(write_generated_shape(shape, dir / "e.off"));
  // The variants alone: an 800-vertex mesh is not refined here.
  AnalyzeOptions unrefined;
  unrefined.refine_below = 0;
  const auto plain = analyze_file(dir / "e.off", unrefined);
  REQUIRE(plain);

  AnalyzeOptions half = unrefined;
  half.keep_fraction = 0.5;
  const auto fewer = analyze_file(dir / "e.off", half);
  REQUIRE(fewer);
  // The report measures the mesh described; what reading found stays the file's.
  const MeshReport& r = fewer->report;
  CHECK(r.vertices == Approx(plain->report.vertices / 2.0).epsilon(0.02));
  CHECK(r.faces == 2 * r.vertices - 4);  // still a closed genus-0 surface
  CHECK(r.edges == 3 * r.vertices - 6);
  CHECK(r.genus == 0);
  CHECK(r.boundary_loops == 0);
  CHECK(r.area == Approx(plain->report.area).epsilon(0.05));
  CHECK(r.input_vertices == plain->report.input_vertices);
  CHECK(r.input_faces == plain->report.input_faces);
  CHECK(fewer->topo.mesh.vertices == r.vertices);
  CHECK(fewer->topo.mesh.faces == r.faces);
  REQUIRE(r.warnings.size() == plain->report.warnings.size() + 1);
  CHECK(r.warnings.back().find("decimated from " + std::to_string(plain->report.vertices) + " to " +
                               std::to_string(r.vertices) + " vertices") != std::string::npos);
  for (const auto& w : plain->report.warnings) CHECK(w.find("variant") == std::string::npos);

  AnalyzeOptions stretched = unrefined;
  stretched.transform = std::array<double, 9>{2, 0, 0, 0, 1, 0, 0, 0, 1};
  const auto s = analyze_file(dir / "e.off", stretched);
  REQUIRE(s);
  REQUIRE(s->topo.diameter > plain->topo.diameter * 1.2);
  CHECK(s->report.vertices == plain->report.vertices);
  CHECK(s->report.faces == plain->report.faces);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const double factor = axis == 0 ? 2.0 : 1.0;
    CHECK(s->report.bbox_min[axis] == Approx(factor * plain->report.bbox_min[axis]));
    CHECK(s->report.bbox_max[axis] == Approx(factor * plain->report.bbox_max[axis]));
  }
  CHECK(s->report.area > plain->report.area * 1.3);
  CHECK(s->topo.mesh.area == s->report.area);
  CHECK(s->report.warnings.back().find("linear map") != std::string::npos);

  AnalyzeOptions bad;
  bad.keep_fraction = 0.0;
  REQUIRE(analyze_file(dir / "e.off", bad).error().code == ErrorCode::bad_parameter);
  REQUIRE(analyze(std::span<const std::byte>{}, std::nullopt).error().code == ErrorCode::empty_input);
  REQUIRE(analyze_file(dir / "missing.off").error().code == ErrorCode::io_error);
}

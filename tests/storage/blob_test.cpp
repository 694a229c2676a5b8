#include "topomatch/storage/blob.hpp"

#include "storage_fixtures.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using namespace topomatch;
using namespace topomatch::storage;

namespace {

void check_same(const MeshReport& a, const MeshReport& b) {
  CHECK(a.format == b.format);
  CHECK(a.binary == b.binary);
  CHECK(a.input_bytes == b.input_bytes);
  CHECK(a.input_vertices == b.input_vertices);
  CHECK(a.input_faces == b.input_faces);
  CHECK(a.vertices == b.vertices);
  CHECK(a.faces == b.faces);
  CHECK(a.edges == b.edges);
  CHECK(a.boundary_loops == b.boundary_loops);
  CHECK(a.genus == b.genus);
  CHECK(a.bbox_min == b.bbox_min);
  CHECK(a.bbox_max == b.bbox_max);
  CHECK(a.area == b.area);
  CHECK(a.components_dropped == b.components_dropped);
  CHECK(a.dropped_area == b.dropped_area);
  CHECK(a.duplicate_vertices_merged == b.duplicate_vertices_merged);
  CHECK(a.isolated_vertices_removed == b.isolated_vertices_removed);
  CHECK(a.degenerate_faces_removed == b.degenerate_faces_removed);
  CHECK(a.duplicate_faces_removed == b.duplicate_faces_removed);
  CHECK(a.non_manifold_vertices_split == b.non_manifold_vertices_split);
  CHECK(a.polygons_triangulated == b.polygons_triangulated);
  CHECK(a.reoriented == b.reoriented);
  CHECK(a.wrapped_parts == b.wrapped_parts);
  CHECK(a.wrap_alpha == b.wrap_alpha);
  CHECK(a.wrap_offset == b.wrap_offset);
  CHECK(a.refined_from == b.refined_from);
  CHECK(a.warnings == b.warnings);
}

MeshReport full_report() {
  MeshReport r;
  r.format = MeshFormat::ply;
  r.binary = true;
  r.input_bytes = 123456789012ull;
  r.input_vertices = 5001;
  r.input_faces = 9998;
  r.vertices = 5000;
  r.faces = 9996;
  r.edges = 14994;
  r.boundary_loops = 2;
  r.genus = -1;
  r.bbox_min = {-1.5, -2.5, -3.5};
  r.bbox_max = {1.0, 2.0, 3.0};
  r.area = 12.75;
  r.components_dropped = 3;
  r.dropped_area = 0.125;
  r.duplicate_vertices_merged = 9;
  r.isolated_vertices_removed = 4;
  r.degenerate_faces_removed = 5;
  r.duplicate_faces_removed = 6;
  r.non_manifold_vertices_split = 7;
  r.polygons_triangulated = 8;
  r.reoriented = true;
  r.wrapped_parts = 3;
  r.wrap_alpha = 0.125;
  r.wrap_offset = 0.03125;
  r.refined_from = 34;
  r.warnings = {"first", std::string(300, 'w')};
  return r;
}

std::span<const std::byte> bytes_of(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

}  // namespace

TEST_CASE("descriptor blob round-trips every field", "[storage][blob]") {
  Descriptor d = testing::synthetic_descriptor(42);
  d.mesh = full_report();
  d.options.depth_first_check = false;
  d.options.g_sum = GSumMode::exact;
  d.options.min_branch_length = 0.125;
  d.options.min_branch_area = 0.0625;
  d.format_version = 7;
  const std::string blob = encode_descriptor(d);
  auto back = decode_descriptor(blob);
  REQUIRE(back);
  CHECK(back->format_version == 7);
  CHECK(back->options.depth_first_check == false);
  CHECK(back->options.bands == 20);
  CHECK(back->options.g_sum == GSumMode::exact);
  CHECK(back->options.min_branch_length == 0.125);
  CHECK(back->options.min_branch_area == 0.0625);
  check_same(back->mesh, d.mesh);
  CHECK(back->diameter == d.diameter);
  CHECK(back->g_min == d.g_min);
  CHECK(back->g_max == d.g_max);
  CHECK(back->g_evaluations == d.g_evaluations);
  REQUIRE(back->points.size() == d.points.size());
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    CHECK(back->points[i].kind == d.points[i].kind);
    CHECK(back->points[i].vertex == d.points[i].vertex);
    CHECK(back->points[i].position == d.points[i].position);
    CHECK(back->points[i].g_norm == d.points[i].g_norm);
    CHECK(back->points[i].curvature == d.points[i].curvature);
  }
  REQUIRE(back->timings.size() == 2);
  CHECK(back->timings[1].stage == "curvature");
  CHECK(back->timings[1].ms == 2.5);
  // The same value encodes to the same bytes (the evaluation cache relies on it).
  CHECK(encode_descriptor(*back) == blob);
}

TEST_CASE("descriptor blob layout is little-endian and starts with magic and version", "[storage][blob]") {
  const std::string blob = encode_descriptor(testing::synthetic_descriptor(1));
  REQUIRE(blob.size() > 12);
  CHECK(blob.substr(0, 4) == "TMDT");
  CHECK(static_cast<unsigned char>(blob[4]) == blob_layout_version);
  CHECK(blob[5] == 0);
  CHECK(blob[6] == 0);
  CHECK(blob[7] == 0);
  // format_version, little-endian.
  static_assert(Descriptor::current_format_version < 256);
  CHECK(static_cast<unsigned char>(blob[8]) == Descriptor::current_format_version);
  CHECK(blob[9] == 0);
}

TEST_CASE("mesh report, d2 and signature blobs round-trip", "[storage][blob]") {
  const MeshReport r = full_report();
  auto report = decode_mesh_report(encode_mesh_report(r));
  REQUIRE(report);
  check_same(*report, r);

  const D2Descriptor h = testing::synthetic_d2(5, 64);
  auto d2 = decode_d2(encode_d2(h));
  REQUIRE(d2);
  CHECK(d2->histogram == h.histogram);
  CHECK(d2->format_version == h.format_version);

  const Signature s = signature(testing::synthetic_descriptor(9, 4, 2, 20));
  auto sig = decode_signature(encode_signature(s));
  REQUIRE(sig);
  CHECK(sig->bands == 20);
  CHECK(sig->maxima == s.maxima);
  CHECK(sig->saddles == s.saddles);
  CHECK(sig->maxima_points == s.maxima_points);
  CHECK(sig->saddle_points == s.saddle_points);
}

TEST_CASE("a descriptor with no points round-trips", "[storage][blob]") {
  Descriptor d;
  auto back = decode_descriptor(encode_descriptor(d));
  REQUIRE(back);
  CHECK(back->points.empty());
}

TEST_CASE("corrupt blobs are corrupt_record, never a crash", "[storage][blob]") {
  const std::string good = encode_descriptor(testing::synthetic_descriptor(3));

  SECTION("empty and short") {
    for (std::size_t n : {0, 3, 4, 7}) {
      auto r = decode_descriptor(std::string_view(good).substr(0, n));
      REQUIRE(!r);
      CHECK(r.error().code == ErrorCode::corrupt_record);
    }
  }
  SECTION("every truncation") {
    for (std::size_t n = 0; n < good.size(); ++n) {
      auto r = decode_descriptor(std::string_view(good).substr(0, n));
      REQUIRE(!r);
      CHECK(r.error().code == ErrorCode::corrupt_record);
    }
  }
  SECTION("trailing byte") {
    auto r = decode_descriptor(good + "x");
    REQUIRE(!r);
    CHECK(r.error().message.find("trailing") != std::string::npos);
  }
  SECTION("wrong magic, other blob kind, unknown layout version") {
    std::string bad = good;
    bad[0] = 'X';
    CHECK(!decode_descriptor(bad));
    CHECK(!decode_descriptor(encode_d2(testing::synthetic_d2(1))));
    CHECK(!decode_d2(good));
    bad = good;
    bad[4] = 9;
    auto r = decode_descriptor(bad);
    REQUIRE(!r);
    CHECK(r.error().message.find("layout version") != std::string::npos);
  }
  SECTION("a NaN is refused") {
    D2Descriptor h = testing::synthetic_d2(1, 8);
    std::string blob = encode_d2(h);
    const std::uint32_t nan = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());
    std::memcpy(blob.data() + blob.size() - 4, &nan, 4);
    auto r = decode_d2(blob);
    REQUIRE(!r);
    CHECK(r.error().message.find("non-finite") != std::string::npos);
  }
  SECTION("a huge count is refused without allocating it") {
    D2Descriptor h = testing::synthetic_d2(1, 8);
    std::string blob = encode_d2(h);
    // Offset 12: magic(4) + layout(4) + format_version(4), then the bin count.
    const std::uint32_t huge = 0xfffffff0u;
    std::memcpy(blob.data() + 12, &huge, 4);
    auto r = decode_d2(blob);
    REQUIRE(!r);
    CHECK(r.error().code == ErrorCode::corrupt_record);
  }
  SECTION("random byte flips never crash and mostly fail") {
    std::mt19937 rng(7);
    int refused = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      std::string bad = good;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= static_cast<char>(1 + rng() % 255);
      auto r = decode_descriptor(bytes_of(bad));
      if (!r) {
        ++refused;
        CHECK(r.error().code == ErrorCode::corrupt_record);
      }
    }
    // Flips inside plain numbers decode to other valid values; flips in the
    // header, counts, kinds or exponents are caught.
    CHECK(refused > 100);
  }
}

TEST_CASE("every field of the stored structs survives encode and decode", "[storage][blob]") {
  // Each field differs from its default, so a field the encoder forgot comes
  // back as the default and fails here, wherever the struct has padding.
  const DescriptorOptions defaults;
  DescriptorOptions o;
  o.depth_first_check = false;
  o.bands = 7;
  o.g_sum = GSumMode::exact;
  o.min_branch_length = 0.125;
  o.min_branch_area = 0.0625;
  CHECK(o.depth_first_check != defaults.depth_first_check);
  CHECK(o.bands != defaults.bands);
  CHECK(o.g_sum != defaults.g_sum);
  CHECK(o.min_branch_length != defaults.min_branch_length);
  CHECK(o.min_branch_area != defaults.min_branch_area);

  const MeshReport r = full_report(), empty_report;
  CHECK(r.format != empty_report.format);
  CHECK(r.binary != empty_report.binary);
  CHECK(r.input_bytes != empty_report.input_bytes);
  CHECK(r.input_vertices != empty_report.input_vertices);
  CHECK(r.input_faces != empty_report.input_faces);
  CHECK(r.vertices != empty_report.vertices);
  CHECK(r.faces != empty_report.faces);
  CHECK(r.edges != empty_report.edges);
  CHECK(r.boundary_loops != empty_report.boundary_loops);
  CHECK(r.genus != empty_report.genus);
  CHECK(r.bbox_min != empty_report.bbox_min);
  CHECK(r.bbox_max != empty_report.bbox_max);
  CHECK(r.area != empty_report.area);
  CHECK(r.components_dropped != empty_report.components_dropped);
  CHECK(r.dropped_area != empty_report.dropped_area);
  CHECK(r.duplicate_vertices_merged != empty_report.duplicate_vertices_merged);
  CHECK(r.isolated_vertices_removed != empty_report.isolated_vertices_removed);
  CHECK(r.degenerate_faces_removed != empty_report.degenerate_faces_removed);
  CHECK(r.duplicate_faces_removed != empty_report.duplicate_faces_removed);
  CHECK(r.non_manifold_vertices_split != empty_report.non_manifold_vertices_split);
  CHECK(r.polygons_triangulated != empty_report.polygons_triangulated);
  CHECK(r.reoriented != empty_report.reoriented);
  CHECK(r.wrapped_parts != empty_report.wrapped_parts);
  CHECK(r.wrap_alpha != empty_report.wrap_alpha);
  CHECK(r.wrap_offset != empty_report.wrap_offset);
  CHECK(r.refined_from != empty_report.refined_from);
  CHECK(r.warnings != empty_report.warnings);

  Descriptor d;
  d.format_version = Descriptor::current_format_version + 4;
  d.mesh = r;
  d.options = o;
  const TopoPoint default_point;
  TopoPoint saddle;  // kind, vertex, position, g_norm and curvature all non-default
  saddle.kind = PointKind::saddle;
  saddle.vertex = 4242;
  saddle.position = {0.5, -1.25, 2.0};
  saddle.g_norm = 0.375;
  saddle.curvature = {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 1.0};
  CHECK(saddle.kind != default_point.kind);
  CHECK(saddle.vertex != default_point.vertex);
  CHECK(saddle.position != default_point.position);
  CHECK(saddle.g_norm != default_point.g_norm);
  CHECK(saddle.curvature != default_point.curvature);
  d.points = {saddle};
  d.diameter = 2.5;
  d.g_min = 0.5;
  d.g_max = 3.25;
  d.g_evaluations = 11;
  d.timings = {{"lsd", 1.5}, {"curvature", 2.75}};
  const Descriptor empty;
  CHECK(d.format_version != empty.format_version);
  CHECK(d.diameter != empty.diameter);
  CHECK(d.g_min != empty.g_min);
  CHECK(d.g_max != empty.g_max);
  CHECK(d.g_evaluations != empty.g_evaluations);

  const std::string blob = encode_descriptor(d);
  auto back = decode_descriptor(blob);
  REQUIRE(back);
  CHECK(back->format_version == d.format_version);
  CHECK(back->options.depth_first_check == o.depth_first_check);
  CHECK(back->options.bands == o.bands);
  CHECK(back->options.g_sum == o.g_sum);
  CHECK(back->options.min_branch_length == o.min_branch_length);
  CHECK(back->options.min_branch_area == o.min_branch_area);
  check_same(back->mesh, r);
  REQUIRE(back->points.size() == 1);
  CHECK(back->points[0].kind == saddle.kind);
  CHECK(back->points[0].vertex == saddle.vertex);
  CHECK(back->points[0].position == saddle.position);
  CHECK(back->points[0].g_norm == saddle.g_norm);
  CHECK(back->points[0].curvature == saddle.curvature);
  CHECK(back->diameter == d.diameter);
  CHECK(back->g_min == d.g_min);
  CHECK(back->g_max == d.g_max);
  CHECK(back->g_evaluations == d.g_evaluations);
  REQUIRE(back->timings.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(back->timings[i].stage == d.timings[i].stage);
    CHECK(back->timings[i].ms == d.timings[i].ms);
  }

  // The head alone gives the options (what Store::collection_options reads).
  auto head = decode_descriptor_options(std::string_view(blob).substr(0, descriptor_options_head_bytes));
  REQUIRE(head);
  CHECK(head->depth_first_check == o.depth_first_check);
  CHECK(head->bands == o.bands);
  CHECK(head->g_sum == o.g_sum);
  CHECK(head->min_branch_length == o.min_branch_length);
  CHECK(head->min_branch_area == o.min_branch_area);
  CHECK(decode_descriptor_options(blob));  // a whole blob is a head too
  auto short_head = decode_descriptor_options(std::string_view(blob).substr(0, descriptor_options_head_bytes - 1));
  REQUIRE(!short_head);
  CHECK(short_head.error().code == ErrorCode::corrupt_record);
  CHECK(!decode_descriptor_options(encode_d2(testing::synthetic_d2(1))));

  auto report = decode_mesh_report(encode_mesh_report(r));
  REQUIRE(report);
  check_same(*report, r);
}

#if defined(__GLIBCXX__) && defined(__x86_64__)
// A tripwire for libstdc++ on x86-64 only (sizes are ABI-dependent, and a
// field that fits in padding does not change them): the blobs list fields one
// by one, so a field added to these structs would silently not be stored. When
// this fails, add the field to storage/src/blob.cpp and to the round-trip test
// above, then update the sizes here.
TEST_CASE("the stored structs have the sizes the blob encoders were written for", "[storage][blob]") {
  CHECK(sizeof(Descriptor) == 368);
  CHECK(sizeof(MeshReport) == 248);
  CHECK(sizeof(DescriptorOptions) == 32);
  CHECK(sizeof(TopoPoint) == 64);
  CHECK(sizeof(StageTiming) == 40);
  CHECK(sizeof(D2Descriptor) == 32);
  CHECK(sizeof(Signature) == 104);
}
#endif

namespace {

SpectralDescriptor small_spectral() {
  SpectralDescriptor d;
  d.options.coarse_vertices = 1500;
  d.options.eigenpairs = 40;
  d.options.point_radius = 0.125;
  d.coarse_vertices = 1499;
  d.zero_modes = 2;
  for (int i = 1; i <= 40; ++i) d.eigenvalues.push_back(0.5f * static_cast<float>(i));
  for (std::size_t i = 0; i < hks_distribution_times.size() * hks_quantiles; ++i)
    d.hks_distribution.push_back(-2.0f + 0.01f * static_cast<float>(i));
  std::array<float, point_hks_times.size()> p{};
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = -1.0f - static_cast<float>(j);
  d.point_hks = {p, p};
  return d;
}

}  // namespace

TEST_CASE("spectral blobs round-trip, and non-finite or non-positive values are corrupt_record", "[storage][blob]") {
  // Every float the reader takes must be finite (Reader::f32) and every
  // eigenvalue positive: ranking orders by these numbers.
  const SpectralDescriptor d = small_spectral();
  auto back = decode_spectral(encode_spectral(d));
  REQUIRE(back);
  CHECK(back->options == d.options);
  CHECK(back->coarse_vertices == d.coarse_vertices);
  CHECK(back->zero_modes == d.zero_modes);
  CHECK(back->eigenvalues == d.eigenvalues);
  CHECK(back->hks_distribution == d.hks_distribution);
  CHECK(back->point_hks == d.point_hks);

  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto corrupt = [](const SpectralDescriptor& bad) {
    const auto decoded = decode_spectral(encode_spectral(bad));
    return !decoded && decoded.error().code == ErrorCode::corrupt_record &&
           (decoded.error().message.find("non-finite") != std::string::npos ||
            decoded.error().message.find("not positive") != std::string::npos);
  };
  for (const float v : {0.0f, -1.0f, nan, inf}) {
    INFO(v);
    SpectralDescriptor bad = d;
    bad.eigenvalues[7] = v;
    CHECK(corrupt(bad));
  }
  for (const float v : {nan, inf, -inf}) {
    INFO(v);
    SpectralDescriptor quantile = d;
    quantile.hks_distribution[20] = v;
    CHECK(corrupt(quantile));
    SpectralDescriptor point = d;
    point.point_hks[1][3] = v;
    CHECK(corrupt(point));
  }
}

namespace {

/// Why decode_spectral refuses the blob of `bad` (a corrupt_record, asserted).
std::string spectral_refusal(const SpectralDescriptor& bad) {
  const auto decoded = decode_spectral(encode_spectral(bad));
  REQUIRE_FALSE(decoded);
  CHECK(decoded.error().code == ErrorCode::corrupt_record);
  return decoded.error().message;
}

}  // namespace

TEST_CASE("spectral blobs: format 2 carries the affine copy, format 1 reads without it", "[storage][blob]") {
  SpectralDescriptor d = small_spectral();
  REQUIRE(d.format_version == SpectralDescriptor::current_format_version);
  for (int i = 1; i <= 30; ++i) d.affine_eigenvalues.push_back(0.7f * static_cast<float>(i));
  for (std::size_t i = 0; i < hks_distribution_times.size() * hks_quantiles; ++i)
    d.affine_hks_distribution.push_back(-3.0f + 0.02f * static_cast<float>(i));
  auto back = decode_spectral(encode_spectral(d));
  REQUIRE(back);
  CHECK(back->affine_eigenvalues == d.affine_eigenvalues);
  CHECK(back->affine_hks_distribution == d.affine_hks_distribution);
  // A model without one (an open sheet) stores two empty arrays.
  SpectralDescriptor none = small_spectral();
  auto back_none = decode_spectral(encode_spectral(none));
  REQUIRE(back_none);
  CHECK(back_none->affine_eigenvalues.empty());
  CHECK(encode_spectral(none).size() == encode_spectral(d).size() - 4 * (30 + 48));
  // Format 1 blobs (written before the affine copy) end after the points:
  // no affine arrays' counts, and no shape term's counts (the harmonics'
  // from format 4 on, the light field's from format 5).
  SpectralDescriptor old = small_spectral();
  old.format_version = 1;
  const std::string old_bytes = encode_spectral(old);
  CHECK(old_bytes.size() == encode_spectral(none).size() - 8 - 4 - 4);
  auto back_old = decode_spectral(old_bytes);
  REQUIRE(back_old);
  CHECK(back_old->format_version == 1);
  CHECK(back_old->affine_eigenvalues.empty());

  SpectralDescriptor negative = d;
  negative.affine_eigenvalues[3] = -1.0f;
  CHECK(spectral_refusal(negative).find("not positive") != std::string::npos);
  SpectralDescriptor half = d;
  half.affine_hks_distribution.clear();
  CHECK(spectral_refusal(half).find("not both present") != std::string::npos);
  SpectralDescriptor short_one = d;
  short_one.affine_hks_distribution.resize(20);
  CHECK(spectral_refusal(short_one).find("affine HKS quantiles") != std::string::npos);
}

TEST_CASE("spectral signature blobs: the affine vectors round-trip, rows written before them read without",
          "[storage][blob]") {
  SpectralSignature s;
  for (int i = 1; i <= 60; ++i) s.log_spectrum.push_back(std::log(2.0f * static_cast<float>(i)));
  for (int i = 1; i <= 30; ++i) s.eigenvalues.push_back(2.0f * static_cast<float>(i));
  s.hks.assign(48, -1.5f);
  s.maxima.assign(18, 0.25f);
  s.maxima_points = {0, 2};
  s.saddles.assign(9, -0.5f);
  s.saddle_points = {1};
  SpectralSignature with = s;
  for (int i = 1; i <= 30; ++i) {
    with.affine_log_spectrum.push_back(std::log(3.0f * static_cast<float>(i)));
    with.affine_eigenvalues.push_back(3.0f * static_cast<float>(i));
  }
  with.affine_hks.assign(48, -2.5f);
  auto back = decode_spectral_signature(encode_spectral_signature(with));
  REQUIRE(back);
  CHECK(back->affine_log_spectrum == with.affine_log_spectrum);
  CHECK(back->affine_eigenvalues == with.affine_eigenvalues);
  CHECK(back->affine_hks == with.affine_hks);
  CHECK(back->maxima_points == with.maxima_points);
  CHECK(back->format_version == SpectralDescriptor::current_format_version);
  // The layout of format 1: the same bytes without the format and the four
  // trailing counts (three affine arrays, the shape term).
  std::string legacy = encode_spectral_signature(s);
  legacy.resize(legacy.size() - 20);
  auto old = decode_spectral_signature(legacy);
  REQUIRE(old);
  CHECK(old->format_version == 1);
  CHECK_FALSE(old->has_affine());
  CHECK(old->hks == s.hks);
  std::string claims_one = encode_spectral_signature(s);
  claims_one[claims_one.size() - 20] = 1;  // format 1 in the layout of format 2
  CHECK_FALSE(decode_spectral_signature(claims_one));
  SpectralSignature partial = with;
  partial.affine_hks.clear();
  const auto bad = decode_spectral_signature(encode_spectral_signature(partial));
  REQUIRE_FALSE(bad);
  CHECK(bad.error().code == ErrorCode::corrupt_record);
}

TEST_CASE("spectral blobs: format 4 carries the shape harmonics and format 5 the light field, each whole or not at all",
          "[storage][blob]") {
  SpectralDescriptor d = small_spectral();
  for (std::size_t i = 0; i < shape_harmonic_floats; ++i) d.shape_harmonics.push_back(0.01f * static_cast<float>(i % 37));
  for (std::size_t i = 0; i < light_field_floats; ++i) d.light_field.push_back(0.02f * static_cast<float>(i % 29));
  auto back = decode_spectral(encode_spectral(d));
  REQUIRE(back);
  CHECK(back->shape_harmonics == d.shape_harmonics);
  CHECK(back->light_field == d.light_field);
  // Format 4 rows have harmonics but no light field, format 3 rows neither.
  SpectralDescriptor four = d;
  four.format_version = 4;
  auto back_four = decode_spectral(encode_spectral(four));
  REQUIRE(back_four);
  CHECK(back_four->shape_harmonics == d.shape_harmonics);
  CHECK(back_four->light_field.empty());
  SpectralDescriptor three = d;
  three.format_version = 3;
  auto back_three = decode_spectral(encode_spectral(three));
  REQUIRE(back_three);
  CHECK(back_three->shape_harmonics.empty());

  SpectralDescriptor short_one = d;
  short_one.shape_harmonics.resize(shape_harmonic_floats / 2);
  CHECK(spectral_refusal(short_one).find("wrong number of shape harmonics") != std::string::npos);
  SpectralDescriptor negative = d;
  negative.shape_harmonics[5] = -0.5f;
  CHECK(spectral_refusal(negative).find("shape harmonics is negative") != std::string::npos);
  SpectralDescriptor short_field = d;
  short_field.light_field.resize(light_field_floats - 1);
  CHECK(spectral_refusal(short_field).find("wrong number of light field") != std::string::npos);
  SpectralDescriptor negative_field = d;
  negative_field.light_field[7] = -0.25f;
  CHECK(spectral_refusal(negative_field).find("light field is negative or not finite") != std::string::npos);

  // The signature's copy, both halves in one vector, round-trips the same way.
  SpectralSignature s;
  s.log_spectrum.assign(60, 0.5f);
  s.eigenvalues.assign(30, 1.5f);
  s.hks.assign(48, -1.0f);
  s.shape = d.shape_harmonics;
  s.shape.insert(s.shape.end(), d.light_field.begin(), d.light_field.end());
  auto sig = decode_spectral_signature(encode_spectral_signature(s));
  REQUIRE(sig);
  CHECK(sig->shape == s.shape);
  SpectralSignature harmonics_only = s;
  harmonics_only.shape.resize(shape_harmonic_floats);  // format 4's length under format 5
  CHECK_FALSE(decode_spectral_signature(encode_spectral_signature(harmonics_only)));
  harmonics_only.format_version = 4;
  auto sig_four = decode_spectral_signature(encode_spectral_signature(harmonics_only));
  REQUIRE(sig_four);
  CHECK(sig_four->shape.size() == shape_harmonic_floats);
}

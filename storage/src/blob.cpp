// Blob encodings of blob.hpp. A Writer appends little-endian fields; a Reader
// consumes them with a bounds check per read and remembers the first failure,
// so each decoder reads straight through and checks once at the end.
#include "topomatch/storage/blob.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace topomatch::storage {
namespace {

using Magic = std::array<char, 4>;
constexpr Magic descriptor_magic = {'T', 'M', 'D', 'T'};
constexpr Magic d2_magic = {'T', 'M', 'D', '2'};
constexpr Magic signature_magic = {'T', 'M', 'S', 'G'};
constexpr Magic report_magic = {'T', 'M', 'M', 'R'};
constexpr Magic spectral_magic = {'T', 'M', 'S', 'P'};
constexpr Magic spectral_signature_magic = {'T', 'M', 'S', 'S'};
constexpr Magic shapedna_magic = {'T', 'M', 'S', 'D'};
/// Bounds of the spectral blobs: eigenvalues kept, quantiles stored.
constexpr std::uint32_t max_blob_eigenvalues = 4'096;
constexpr std::size_t point_floats = point_hks_times.size();

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

template <class U>
U to_little(U value) noexcept {
  if constexpr (std::endian::native == std::endian::big) return std::byteswap(value);
  return value;
}

class Writer {
public:
  explicit Writer(const Magic& magic) {
    out_.append(magic.data(), magic.size());
    u32(blob_layout_version);
  }
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) { raw(to_little(v)); }
  void u64(std::uint64_t v) { raw(to_little(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void string(std::string_view s) {
    count(s.size());
    out_.append(s);
  }
  std::string take() { return std::move(out_); }

private:
  template <class U>
  void raw(U v) {
    char bytes[sizeof(U)];
    std::memcpy(bytes, &v, sizeof(U));
    out_.append(bytes, sizeof(U));
  }
  std::string out_;
};

class Reader {
public:
  Reader(std::span<const std::byte> bytes, const Magic& magic, std::string_view what)
      : data_(bytes), what_(what) {
    Magic found{};
    if (data_.size() < found.size()) {
      fail("shorter than its header");
      return;
    }
    std::memcpy(found.data(), data_.data(), found.size());
    pos_ = found.size();
    if (found != magic) {
      fail("wrong magic");
      return;
    }
    const std::uint32_t layout = u32();
    if (ok() && layout != blob_layout_version) fail("unknown layout version " + std::to_string(layout));
  }

  bool ok() const noexcept { return error_.empty(); }
  void fail(std::string why) {
    if (ok()) error_ = std::move(why);
  }

  std::uint8_t u8() {
    std::uint8_t v = 0;
    raw(v);
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    raw(v);
    return to_little(v);
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    raw(v);
    return to_little(v);
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  float f32() {
    const float v = std::bit_cast<float>(u32());
    if (!std::isfinite(v)) fail("non-finite number");
    return v;
  }
  double f64() {
    const double v = std::bit_cast<double>(u64());
    if (!std::isfinite(v)) fail("non-finite number");
    return v;
  }
  bool boolean() {
    const std::uint8_t v = u8();
    if (v > 1) fail("bad boolean");
    return v == 1;
  }
  /// A count bounded by `limit` and by the bytes left (each item is at least
  /// `min_item_bytes`), so that a corrupt count never drives an allocation.
  std::uint32_t count(std::uint32_t limit, std::size_t min_item_bytes) {
    const std::uint32_t n = u32();
    if (!ok()) return 0;
    if (n > limit) {
      fail("count " + std::to_string(n) + " over the limit " + std::to_string(limit));
      return 0;
    }
    if (min_item_bytes > 0 && n > remaining() / min_item_bytes) {
      fail("count " + std::to_string(n) + " larger than the bytes left");
      return 0;
    }
    return n;
  }
  std::string string() {
    const std::uint32_t n = count(max_blob_string, 1);
    if (!ok()) return {};
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }

  std::size_t position() const noexcept { return pos_; }
  bool at_end() const noexcept { return pos_ == data_.size(); }

  /// The decoded value, or corrupt_record when any read failed or bytes remain.
  template <class T>
  Expected<T> finish(T&& value) {
    if (ok() && pos_ != data_.size()) fail(std::to_string(data_.size() - pos_) + " trailing bytes");
    if (!ok()) return make_error(ErrorCode::corrupt_record, std::string(what_) + " blob: " + error_);
    return std::forward<T>(value);
  }

private:
  std::size_t remaining() const noexcept { return data_.size() - pos_; }
  template <class U>
  void raw(U& v) {
    if (!ok()) return;
    if (remaining() < sizeof(U)) return fail("truncated");
    std::memcpy(&v, data_.data() + pos_, sizeof(U));
    pos_ += sizeof(U);
  }

  std::span<const std::byte> data_;
  std::size_t pos_ = 0;
  std::string_view what_;
  std::string error_;
};

std::span<const std::byte> as_bytes(std::string_view s) noexcept { return std::as_bytes(std::span(s.data(), s.size())); }

/// The fields of how the surface described was made (wrap, refinement):
/// in descriptor blobs of format 3 on, and at the end of a report blob
/// written since (an older one ends before them).
constexpr std::uint32_t surface_fields_since = 3;

void write_surface(Writer& w, const MeshReport& r) {
  w.u32(r.wrapped_parts);
  w.f64(r.wrap_alpha);
  w.f64(r.wrap_offset);
  w.u64(r.refined_from);
}

void read_surface(Reader& in, MeshReport& r) {
  r.wrapped_parts = in.u32();
  r.wrap_alpha = in.f64();
  r.wrap_offset = in.f64();
  r.refined_from = in.u64();
}

void write_report(Writer& w, const MeshReport& r) {
  w.u8(static_cast<std::uint8_t>(r.format));
  w.boolean(r.binary);
  w.u64(r.input_bytes);
  w.u64(r.input_vertices);
  w.u64(r.input_faces);
  w.u64(r.vertices);
  w.u64(r.faces);
  w.u64(r.edges);
  w.u32(r.boundary_loops);
  w.i64(r.genus);
  for (double v : r.bbox_min) w.f64(v);
  for (double v : r.bbox_max) w.f64(v);
  w.f64(r.area);
  w.u32(r.components_dropped);
  w.f64(r.dropped_area);
  w.u64(r.duplicate_vertices_merged);
  w.u64(r.isolated_vertices_removed);
  w.u64(r.degenerate_faces_removed);
  w.u64(r.duplicate_faces_removed);
  w.u64(r.non_manifold_vertices_split);
  w.u64(r.polygons_triangulated);
  w.boolean(r.reoriented);
  w.count(r.warnings.size());
  for (const auto& s : r.warnings) w.string(s);
}

MeshReport read_report(Reader& in) {
  MeshReport r;
  const std::uint8_t format = in.u8();
  if (format > static_cast<std::uint8_t>(MeshFormat::stl)) in.fail("unknown mesh format");
  r.format = static_cast<MeshFormat>(format);
  r.binary = in.boolean();
  r.input_bytes = in.u64();
  r.input_vertices = in.u64();
  r.input_faces = in.u64();
  r.vertices = in.u64();
  r.faces = in.u64();
  r.edges = in.u64();
  r.boundary_loops = in.u32();
  r.genus = in.i64();
  for (double& v : r.bbox_min) v = in.f64();
  for (double& v : r.bbox_max) v = in.f64();
  r.area = in.f64();
  r.components_dropped = in.u32();
  r.dropped_area = in.f64();
  r.duplicate_vertices_merged = in.u64();
  r.isolated_vertices_removed = in.u64();
  r.degenerate_faces_removed = in.u64();
  r.duplicate_faces_removed = in.u64();
  r.non_manifold_vertices_split = in.u64();
  r.polygons_triangulated = in.u64();
  r.reoriented = in.boolean();
  const std::uint32_t warnings = in.count(max_blob_strings, 4);
  for (std::uint32_t i = 0; i < warnings && in.ok(); ++i) r.warnings.push_back(in.string());
  return r;
}

}  // namespace

namespace {

void write_options(Writer& w, const DescriptorOptions& o) {
  w.boolean(o.depth_first_check);
  w.u32(static_cast<std::uint32_t>(o.bands));
  w.u8(static_cast<std::uint8_t>(o.g_sum));
  w.u32(0);  // once the extraction's thread count, which sets no result; kept for the layout
  w.f64(o.min_branch_length);
  w.f64(o.min_branch_area);
}

DescriptorOptions read_options(Reader& in) {
  DescriptorOptions o;
  o.depth_first_check = in.boolean();
  const std::uint32_t bands = in.u32();
  if (bands > max_blob_bands) in.fail("bands over the limit");
  o.bands = static_cast<int>(bands);
  const std::uint8_t g_sum = in.u8();
  if (g_sum > static_cast<std::uint8_t>(GSumMode::exact)) in.fail("unknown g_sum mode");
  o.g_sum = static_cast<GSumMode>(g_sum);
  in.u32();  // the retired thread count
  o.min_branch_length = in.f64();
  o.min_branch_area = in.f64();
  return o;
}

}  // namespace

std::string encode_descriptor(const Descriptor& d) {
  Writer w(descriptor_magic);
  w.u32(d.format_version);
  write_options(w, d.options);
  write_report(w, d.mesh);
  if (d.format_version >= surface_fields_since) write_surface(w, d.mesh);
  w.f64(d.diameter);
  w.f64(d.g_min);
  w.f64(d.g_max);
  w.u32(static_cast<std::uint32_t>(d.g_evaluations));
  w.count(d.points.size());
  for (const TopoPoint& p : d.points) {
    w.u8(static_cast<std::uint8_t>(p.kind));
    w.u32(p.vertex);
    for (double v : p.position) w.f64(v);
    w.f64(p.g_norm);
    w.count(p.curvature.size());
    for (double v : p.curvature) w.f64(v);
  }
  w.count(d.timings.size());
  for (const StageTiming& t : d.timings) {
    w.string(t.stage);
    w.f64(t.ms);
  }
  return w.take();
}

Expected<Descriptor> decode_descriptor(std::span<const std::byte> bytes) {
  Reader in(bytes, descriptor_magic, "descriptor");
  Descriptor d;
  d.format_version = in.u32();
  d.options = read_options(in);
  const auto bands = static_cast<std::uint32_t>(d.options.bands);
  d.mesh = read_report(in);
  if (d.format_version >= surface_fields_since) read_surface(in, d.mesh);
  d.diameter = in.f64();
  d.g_min = in.f64();
  d.g_max = in.f64();
  const std::uint32_t evaluations = in.u32();
  if (evaluations > static_cast<std::uint32_t>(INT32_MAX)) in.fail("g_evaluations out of range");
  d.g_evaluations = static_cast<int>(evaluations);
  // kind, vertex, position, g_norm, curvature count: 1 + 4 + 24 + 8 + 4 bytes at least.
  const std::uint32_t points = in.count(max_blob_points, 41);
  d.points.reserve(points);
  for (std::uint32_t i = 0; i < points && in.ok(); ++i) {
    TopoPoint p;
    const std::uint8_t kind = in.u8();
    if (kind > static_cast<std::uint8_t>(PointKind::saddle)) in.fail("unknown point kind");
    p.kind = static_cast<PointKind>(kind);
    p.vertex = in.u32();
    for (double& v : p.position) v = in.f64();
    p.g_norm = in.f64();
    const std::uint32_t n = in.count(max_blob_bands, 8);
    if (in.ok() && n != bands) in.fail("point curvature size differs from bands");
    p.curvature.resize(in.ok() ? n : 0);
    for (double& v : p.curvature) v = in.f64();
    d.points.push_back(std::move(p));
  }
  const std::uint32_t timings = in.count(max_blob_strings, 12);
  for (std::uint32_t i = 0; i < timings && in.ok(); ++i) {
    StageTiming t;
    t.stage = in.string();
    t.ms = in.f64();
    d.timings.push_back(std::move(t));
  }
  return in.finish(std::move(d));
}

Expected<Descriptor> decode_descriptor(std::string_view bytes) { return decode_descriptor(as_bytes(bytes)); }

Expected<DescriptorOptions> decode_descriptor_options(std::string_view head) {
  head = head.substr(0, std::min(head.size(), descriptor_options_head_bytes));
  Reader in(as_bytes(head), descriptor_magic, "descriptor");
  in.u32();  // format_version
  DescriptorOptions o = read_options(in);
  assert(!in.ok() || in.position() == descriptor_options_head_bytes);
  return in.finish(std::move(o));
}

std::string encode_d2(const D2Descriptor& d) {
  Writer w(d2_magic);
  w.u32(d.format_version);
  w.count(d.histogram.size());
  for (float v : d.histogram) w.f32(v);
  return w.take();
}

Expected<D2Descriptor> decode_d2(std::span<const std::byte> bytes) {
  Reader in(bytes, d2_magic, "d2");
  D2Descriptor d;
  d.format_version = in.u32();
  const std::uint32_t bins = in.count(max_blob_bins, 4);
  if (in.ok() && bins == 0) in.fail("empty histogram");
  d.histogram.resize(in.ok() ? bins : 0);
  for (float& v : d.histogram) v = in.f32();
  return in.finish(std::move(d));
}

Expected<D2Descriptor> decode_d2(std::string_view bytes) { return decode_d2(as_bytes(bytes)); }

std::string encode_signature(const Signature& s) {
  Writer w(signature_magic);
  w.u32(s.bands);
  w.count(s.maxima_points.size());
  for (std::uint32_t v : s.maxima_points) w.u32(v);
  w.count(s.saddle_points.size());
  for (std::uint32_t v : s.saddle_points) w.u32(v);
  w.count(s.maxima.size());
  for (float v : s.maxima) w.f32(v);
  w.count(s.saddles.size());
  for (float v : s.saddles) w.f32(v);
  return w.take();
}

Expected<Signature> decode_signature(std::span<const std::byte> bytes) {
  Reader in(bytes, signature_magic, "signature");
  Signature s;
  const std::uint32_t bands = in.u32();
  if (bands > max_blob_bands) in.fail("bands over the limit");
  s.bands = static_cast<std::uint16_t>(in.ok() ? bands : 0);
  const auto read_indices = [&](std::vector<std::uint32_t>& out) {
    out.resize(in.count(max_blob_points, 4));
    for (auto& v : out) v = in.u32();
  };
  const auto read_floats = [&](std::vector<float>& out, std::size_t points) {
    const std::uint32_t n = in.count(max_blob_points * (max_blob_bands + 1), 4);
    if (in.ok() && n != points * (std::size_t{bands} + 1)) in.fail("float array size is not (1 + bands) per point");
    out.resize(in.ok() ? n : 0);
    for (float& v : out) v = in.f32();
  };
  read_indices(s.maxima_points);
  read_indices(s.saddle_points);
  read_floats(s.maxima, s.maxima_points.size());
  read_floats(s.saddles, s.saddle_points.size());
  return in.finish(std::move(s));
}

Expected<Signature> decode_signature(std::string_view bytes) { return decode_signature(as_bytes(bytes)); }

namespace {

/// The shape term's floats: none, or exactly `length` finite non-negative
/// ones (norms and magnitudes).
std::vector<float> shape_floats(Reader& in, std::size_t length, const char* what) {
  std::vector<float> out(in.count(static_cast<std::uint32_t>(length), 4));
  if (in.ok() && !out.empty() && out.size() != length) in.fail(std::string("wrong number of ") + what);
  for (float& v : out) {
    v = in.f32();
    if (in.ok() && !(v >= 0.0f && std::isfinite(v))) in.fail(std::string("a value of the ") + what + " is negative or not finite");
  }
  return out;
}

}  // namespace

std::string encode_spectral(const SpectralDescriptor& d) {
  Writer w(spectral_magic);
  w.u32(d.format_version);
  w.u32(d.options.coarse_vertices);
  w.u32(d.options.eigenpairs);
  w.f64(d.options.point_radius);
  w.u32(d.coarse_vertices);
  w.u32(d.zero_modes);
  w.count(d.eigenvalues.size());
  for (float v : d.eigenvalues) w.f32(v);
  w.count(d.hks_distribution.size());
  for (float v : d.hks_distribution) w.f32(v);
  w.count(d.point_hks.size());
  for (const auto& p : d.point_hks)
    for (float v : p) w.f32(v);
  // Format 2 on: the affine copy's terms (possibly empty).
  if (d.format_version >= 2) {
    for (const auto* floats : {&d.affine_eigenvalues, &d.affine_hks_distribution}) {
      w.count(floats->size());
      for (float v : *floats) w.f32(v);
    }
  }
  // Format 4 on: the shape term.
  if (d.format_version >= 4) {
    w.count(d.shape_harmonics.size());
    for (float v : d.shape_harmonics) w.f32(v);
  }
  // Format 5 on: its light field.
  if (d.format_version >= 5) {
    w.count(d.light_field.size());
    for (float v : d.light_field) w.f32(v);
  }
  return w.take();
}

Expected<SpectralDescriptor> decode_spectral(std::span<const std::byte> bytes) {
  Reader in(bytes, spectral_magic, "spectral");
  SpectralDescriptor d;
  d.format_version = in.u32();
  d.options.coarse_vertices = in.u32();
  d.options.eigenpairs = in.u32();
  d.options.point_radius = in.f64();
  d.coarse_vertices = in.u32();
  d.zero_modes = in.u32();
  d.eigenvalues.resize(in.count(max_blob_eigenvalues, 4));
  for (float& v : d.eigenvalues) {
    v = in.f32();
    if (in.ok() && !(v > 0.0f)) in.fail("an eigenvalue is not positive");
  }
  const std::uint32_t quantiles = in.count(max_blob_eigenvalues, 4);
  if (in.ok() && quantiles != hks_distribution_times.size() * hks_quantiles) in.fail("wrong number of HKS quantiles");
  d.hks_distribution.resize(in.ok() ? quantiles : 0);
  for (float& v : d.hks_distribution) v = in.f32();
  d.point_hks.resize(in.count(max_blob_points, 4 * point_floats));
  for (auto& p : d.point_hks)
    for (float& v : p) v = in.f32();
  if (in.ok() && d.format_version >= 2) {
    d.affine_eigenvalues.resize(in.count(max_blob_eigenvalues, 4));
    for (float& v : d.affine_eigenvalues) {
      v = in.f32();
      if (in.ok() && !(v > 0.0f)) in.fail("an affine eigenvalue is not positive");
    }
    const std::uint32_t affine_quantiles = in.count(max_blob_eigenvalues, 4);
    if (in.ok() && (affine_quantiles == 0) != d.affine_eigenvalues.empty())
      in.fail("the affine eigenvalues and HKS quantiles are not both present");
    if (in.ok() && affine_quantiles != 0 && affine_quantiles != hks_distribution_times.size() * hks_quantiles)
      in.fail("wrong number of affine HKS quantiles");
    d.affine_hks_distribution.resize(in.ok() ? affine_quantiles : 0);
    for (float& v : d.affine_hks_distribution) v = in.f32();
  }
  if (in.ok() && d.format_version >= 4) d.shape_harmonics = shape_floats(in, shape_harmonic_floats, "shape harmonics");
  if (in.ok() && d.format_version >= 5) d.light_field = shape_floats(in, light_field_floats, "light field");
  return in.finish(std::move(d));
}

Expected<SpectralDescriptor> decode_spectral(std::string_view bytes) { return decode_spectral(as_bytes(bytes)); }

Expected<SpectralOptions> decode_spectral_options(std::string_view head) {
  head = head.substr(0, std::min(head.size(), spectral_options_head_bytes));
  Reader in(as_bytes(head), spectral_magic, "spectral");
  in.u32();  // format_version
  SpectralOptions o;
  o.coarse_vertices = in.u32();
  o.eigenpairs = in.u32();
  o.point_radius = in.f64();
  assert(!in.ok() || in.position() == spectral_options_head_bytes);
  return in.finish(std::move(o));
}

std::string encode_spectral_signature(const SpectralSignature& s) {
  Writer w(spectral_signature_magic);
  for (const auto* floats : {&s.log_spectrum, &s.eigenvalues, &s.hks, &s.maxima, &s.saddles}) {
    w.count(floats->size());
    for (float v : *floats) w.f32(v);
  }
  for (const auto* indices : {&s.maxima_points, &s.saddle_points}) {
    w.count(indices->size());
    for (std::uint32_t v : *indices) w.u32(v);
  }
  if (s.format_version < 2) return w.take();  // format 1's layout: nothing after the points
  w.u32(s.format_version);
  for (const auto* floats : {&s.affine_log_spectrum, &s.affine_eigenvalues, &s.affine_hks}) {
    w.count(floats->size());
    for (float v : *floats) w.f32(v);
  }
  if (s.format_version < 4) return w.take();
  w.count(s.shape.size());
  for (float v : s.shape) w.f32(v);
  return w.take();
}

Expected<SpectralSignature> decode_spectral_signature(std::span<const std::byte> bytes) {
  Reader in(bytes, spectral_signature_magic, "spectral signature");
  SpectralSignature s;
  for (auto* floats : {&s.log_spectrum, &s.eigenvalues, &s.hks, &s.maxima, &s.saddles}) {
    floats->resize(in.count(max_blob_points * point_floats, 4));
    for (float& v : *floats) v = in.f32();
  }
  for (auto* indices : {&s.maxima_points, &s.saddle_points}) {
    indices->resize(in.count(max_blob_points, 4));
    for (std::uint32_t& v : *indices) v = in.u32();
  }
  // Rows written for format 1 end here (storage leaves them out of the
  // spectral method until reindex); later ones carry the format and the
  // affine copy's vectors.
  s.format_version = 1;
  if (in.ok() && !in.at_end()) {
    s.format_version = in.u32();
    if (in.ok() && s.format_version < 2) in.fail("format " + std::to_string(s.format_version) + " in the layout of format 2");
    for (auto* floats : {&s.affine_log_spectrum, &s.affine_eigenvalues, &s.affine_hks}) {
      floats->resize(in.count(max_blob_eigenvalues, 4));
      for (float& v : *floats) v = in.f32();
    }
    if (in.ok() && (s.affine_log_spectrum.empty() != s.affine_eigenvalues.empty() ||
                    s.affine_log_spectrum.empty() != s.affine_hks.empty()))
      in.fail("the affine vectors are not all present or all absent");
    if (in.ok() && s.format_version >= 4)
      s.shape = s.format_version >= 5 ? shape_floats(in, shape_term_floats, "shape term")
                                      : shape_floats(in, shape_harmonic_floats, "shape harmonics");
  }
  if (in.ok() && (s.maxima.size() != point_floats * s.maxima_points.size() ||
                  s.saddles.size() != point_floats * s.saddle_points.size()))
    in.fail("point float arrays are not 9 per point");
  return in.finish(std::move(s));
}

Expected<SpectralSignature> decode_spectral_signature(std::string_view bytes) {
  return decode_spectral_signature(as_bytes(bytes));
}

std::string encode_shapedna(const ShapeDnaDescriptor& d) {
  Writer w(shapedna_magic);
  w.u32(d.format_version);
  w.count(d.eigenvalues.size());
  for (float v : d.eigenvalues) w.f32(v);
  return w.take();
}

Expected<ShapeDnaDescriptor> decode_shapedna(std::span<const std::byte> bytes) {
  Reader in(bytes, shapedna_magic, "shapedna");
  ShapeDnaDescriptor d;
  d.format_version = in.u32();
  const std::uint32_t n = in.count(ShapeDnaDescriptor::eigenvalue_count, 4);
  if (in.ok() && n == 0) in.fail("no eigenvalue");
  d.eigenvalues.resize(in.ok() ? n : 0);
  for (float& v : d.eigenvalues) v = in.f32();
  return in.finish(std::move(d));
}

Expected<ShapeDnaDescriptor> decode_shapedna(std::string_view bytes) { return decode_shapedna(as_bytes(bytes)); }

std::string encode_mesh_report(const MeshReport& report) {
  Writer w(report_magic);
  write_report(w, report);
  write_surface(w, report);
  return w.take();
}

Expected<MeshReport> decode_mesh_report(std::span<const std::byte> bytes) {
  Reader in(bytes, report_magic, "mesh report");
  MeshReport r = read_report(in);
  if (in.ok() && !in.at_end()) read_surface(in, r);
  return in.finish(std::move(r));
}

Expected<MeshReport> decode_mesh_report(std::string_view bytes) { return decode_mesh_report(as_bytes(bytes)); }

}  // namespace topomatch::storage

#include "topomatch/eval/features.hpp"

#include "topomatch/base/read_file.hpp"
#include "topomatch/base/run_pipeline.hpp"
#include "topomatch/base/sha256.hpp"
#include "topomatch/base/write_file.hpp"
#include "topomatch/storage/blob.hpp"

#include <algorithm>
#include <sstream>

namespace topomatch::eval {

namespace {

namespace fs = std::filesystem;

std::span<const std::byte> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

/// SHA-256 of the running executable, computed once ("unknown" when it cannot be read).
const std::string& executable_fingerprint() {
  static const std::string fingerprint = [] {
    auto exe = read_file("/proc/self/exe");
    return exe ? sha256_hex(as_bytes(*exe)) : std::string("unknown");
  }();
  return fingerprint;
}

/// The cache's file names of one extraction: each descriptor is keyed by
/// what it depends on alone (so that a run asking for fewer methods reuses
/// the entries of one that asked for more): the executable, the file's
/// bytes, the variant, the read options and its own format version and
/// options (the spectral descriptor also the points it signs).
struct EntryFiles {
  fs::path topo, spectral, shapedna, d2;
};

EntryFiles entry_files(const fs::path& dir, std::string_view bytes, Variant variant, const AnalyzeOptions& o) {
  const auto hash = [](const std::string& text) { return sha256_hex(as_bytes(text)); };
  const std::string base = executable_fingerprint() + '|' + sha256_hex(as_bytes(bytes)) + '|' +
                           std::string(to_string(variant)) + "|read" + std::to_string(o.read.keep_largest_component) +
                           std::to_string(o.read.wrap_parts) + "|refine" + std::to_string(o.refine_below) + "," +
                           std::to_string(o.refine_vertices);
  // Each descriptor's format version and options, as its stored blob begins.
  Descriptor topo_head;
  topo_head.options = o.descriptor;
  SpectralDescriptor spectral_head;
  spectral_head.options = o.spectral;
  const std::string topo = base + "|topo|" + hash(storage::encode_descriptor(topo_head));
  return {dir / (hash(topo) + ".topo"), dir / (hash(topo + "|spectral|" + hash(storage::encode_spectral(spectral_head))) + ".spectral"),
          dir / (hash(base + "|shapedna" + std::to_string(ShapeDnaDescriptor::current_format_version)) + ".shapedna"),
          dir / (hash(base + "|d2" + std::to_string(D2Descriptor::current_format_version) + '|' + std::to_string(o.d2.pairs) +
                      '|' + std::to_string(o.d2.bins) + '|' + std::to_string(o.d2.seed)) +
                 ".d2")};
}

/// `decode` of the file at `path` into `slot`; false when the file is
/// missing or does not decode.
template <class T, class Decode>
bool read_cached(const fs::path& path, std::optional<T>& slot, Decode decode) {
  auto bytes = read_file(path);
  if (!bytes) return false;
  auto value = decode(*bytes);
  if (!value) return false;
  slot = std::move(*value);
  return true;
}

std::optional<Features> cached_features(const EntryFiles& files, const AnalyzeOptions& o) {
  std::optional<Descriptor> topo;
  Features f;
  if (!read_cached(files.topo, topo, [](const std::string& b) { return storage::decode_descriptor(b); })) return std::nullopt;
  if (o.with_spectral &&
      !read_cached(files.spectral, f.spectral, [](const std::string& b) { return storage::decode_spectral(b); }))
    return std::nullopt;
  if (o.with_shapedna &&
      !read_cached(files.shapedna, f.shapedna, [](const std::string& b) { return storage::decode_shapedna(b); }))
    return std::nullopt;
  if (o.with_d2 && !read_cached(files.d2, f.d2, [](const std::string& b) { return storage::decode_d2(b); }))
    return std::nullopt;
  if (f.spectral && f.spectral->point_hks.size() != topo->points.size()) return std::nullopt;
  f.topo = std::move(*topo);
  f.cached = true;
  return f;
}

void complete(Features& f) {
  f.signature = signature(f.topo);
  if (f.spectral) f.spectral_signature = spectral_signature(*f.spectral, f.topo);
}

Expected<Features> extract_one(const ExtractJob& job, const FeatureOptions& options) {
  auto bytes = read_file(job.file);
  if (!bytes) return std::unexpected(bytes.error());
  const AnalyzeOptions analyze_options = variant_options(options.analyze, job.variant);
  std::optional<EntryFiles> files;
  if (options.cache_dir) {
    files = entry_files(*options.cache_dir, *bytes, job.variant, analyze_options);
    if (auto hit = cached_features(*files, analyze_options)) {
      complete(*hit);
      return std::move(*hit);
    }
  }
  // Files in parallel already fill the cores: one thread per extraction.
  auto analysis = analyze(as_bytes(*bytes), mesh_format_from_name(job.file.extension().string()), analyze_options,
                          Execution{options.jobs > 1 ? 1u : 0u});
  if (!analysis) return std::unexpected(analysis.error());
  Features f;
  f.topo = std::move(analysis->topo);
  f.spectral = std::move(analysis->spectral);
  f.shapedna = std::move(analysis->shapedna);
  f.d2 = std::move(analysis->d2);
  f.extract_ms = analysis->total_ms;
  complete(f);
  if (files) {
    // A cache that cannot be written only costs a later re-extraction.
    (void)write_file(files->topo, storage::encode_descriptor(f.topo));
    if (f.spectral) (void)write_file(files->spectral, storage::encode_spectral(*f.spectral));
    if (f.shapedna) (void)write_file(files->shapedna, storage::encode_shapedna(*f.shapedna));
    if (f.d2) (void)write_file(files->d2, storage::encode_d2(*f.d2));
  }
  return f;
}

}  // namespace

std::vector<Expected<Features>> extract_all(std::span<const ExtractJob> jobs, const FeatureOptions& options,
                                            const std::function<void()>& done) {
  std::vector<Expected<Features>> results(jobs.size(), make_error(ErrorCode::internal_error, "not extracted"));
  if (options.cache_dir) {
    std::error_code ec;
    fs::create_directories(*options.cache_dir, ec);
  }
  run_pipeline<Expected<Features>>(
      jobs.size(), std::max(1u, options.jobs),
      [&](std::size_t i) {
        // A bug deep inside one file must not take the others down.
        return result_or_internal_error<Expected<Features>>([&] { return extract_one(jobs[i], options); });
      },
      [&](std::size_t i, Expected<Features>&& features) {
        results[i] = std::move(features);
        if (done) done();
      });
  return results;
}

}  // namespace topomatch::eval

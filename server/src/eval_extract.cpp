// Extraction with a content-addressed cache. A cache entry is named by the
// SHA-256 of the file's bytes and of everything that changes the features
// (variant, descriptor and D2 options, their format versions, and the
// topomatch executable itself), so a stale entry can never be read back:
// changing any of them changes the name. The executable is part of the key
// because extraction code changes far more often than its format version is
// bumped while the method is being tuned; a rebuild costs one re-extraction,
// a stale cache would cost wrong figures. The
// entry holds the storage blob encodings (storage/blob.hpp) of the descriptor
// and the D2 histogram, so a corrupt entry is detected and re-extracted.
#include "eval_extract.hpp"

#include "eval_progress.hpp"

#include "topomatch/sha256.hpp"
#include "topomatch/storage/blob.hpp"

#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

namespace topomatch::cli {

namespace {

namespace fs = std::filesystem;

// Angles and factors of the protocol's variants (docs/evaluation.md).
constexpr double rotation_radians = 0.7853981633974483;  // 45 degrees
constexpr double stretch = 1.5, squeeze = 0.75;

std::array<double, 9> rotation(int axis, double r) {
  const double c = std::cos(r), s = std::sin(r);
  if (axis == 0) return {1, 0, 0, 0, c, -s, 0, s, c};
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

Expected<std::string> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::io_error, "cannot open " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return make_error(ErrorCode::io_error, "cannot read " + path.string());
  return std::move(s).str();
}

std::span<const std::byte> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

/// SHA-256 of the running executable, computed once ("unknown" when it cannot be read).
const std::string& executable_fingerprint() {
  static const std::string fingerprint = [] {
    auto exe = file_bytes("/proc/self/exe");
    return exe ? sha256_hex(as_bytes(*exe)) : std::string("unknown");
  }();
  return fingerprint;
}

std::string cache_key(std::string_view bytes, Variant variant, const AnalyzeOptions& o) {
  std::ostringstream k;
  k.precision(17);
  k << executable_fingerprint() << '|' << sha256_hex(as_bytes(bytes)) << '|' << to_string(variant) << "|topo" << Descriptor::current_format_version
    << '|' << o.descriptor.bands << '|' << o.descriptor.depth_first_check << '|'
    << o.descriptor.min_branch_length << '|' << o.descriptor.min_branch_area << '|' << static_cast<int>(o.descriptor.g_sum)
    << "|d2" << D2Descriptor::current_format_version << '|' << o.d2.pairs << '|' << o.d2.bins << '|' << o.d2.seed
    << "|read" << o.read.keep_largest_component;
  return sha256_hex(as_bytes(k.str()));
}

std::optional<Features> cached_features(const fs::path& dir, const std::string& key) {
  auto topo_bytes = file_bytes(dir / (key + ".topo"));
  auto d2_bytes = file_bytes(dir / (key + ".d2"));
  if (!topo_bytes || !d2_bytes) return std::nullopt;
  auto topo = storage::decode_descriptor(*topo_bytes);
  auto d2 = storage::decode_d2(*d2_bytes);
  if (!topo || !d2) return std::nullopt;
  Features f;
  f.topo = std::move(*topo);
  f.d2 = std::move(*d2);
  f.cached = true;
  return f;
}

/// Writes through a temporary name and renames, so that a reader (or a run
/// killed half-way) never sees a partial entry.
void put_cache_file(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) return;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
}

Expected<Features> extract_one(const ExtractJob& job, const ExtractOptions& options) {
  auto bytes = file_bytes(job.file);
  if (!bytes) return std::unexpected(bytes.error());
  const AnalyzeOptions analyze_options = variant_options(options.analyze, job.variant);
  std::string key;
  if (options.cache_dir) {
    key = cache_key(*bytes, job.variant, analyze_options);
    if (auto hit = cached_features(*options.cache_dir, key)) {
      hit->signature = signature(hit->topo);
      return std::move(*hit);
    }
  }
  auto analysis = analyze(as_bytes(*bytes), mesh_format_from_name(job.file.extension().string()), analyze_options);
  if (!analysis) return std::unexpected(analysis.error());
  Features f;
  f.topo = std::move(analysis->topo);
  f.d2 = analysis->d2.value_or(D2Descriptor{});
  f.extract_ms = analysis->total_ms;
  f.signature = signature(f.topo);
  if (options.cache_dir) {
    put_cache_file(*options.cache_dir / (key + ".topo"), storage::encode_descriptor(f.topo));
    put_cache_file(*options.cache_dir / (key + ".d2"), storage::encode_d2(f.d2));
  }
  return f;
}

}  // namespace

std::string_view to_string(Variant variant) noexcept {
  switch (variant) {
    case Variant::original: return "original";
    case Variant::rotate_xy: return "rotate_xy";
    case Variant::rotate_yz: return "rotate_yz";
    case Variant::scale_xy: return "scale_xy";
    case Variant::scale_yz: return "scale_yz";
    case Variant::keep75: return "keep75";
    case Variant::keep50: return "keep50";
    case Variant::keep25: return "keep25";
  }
  return "original";
}

AnalyzeOptions variant_options(AnalyzeOptions o, Variant variant) {
  switch (variant) {
    case Variant::original: break;
    case Variant::rotate_xy: o.transform = rotation(2, rotation_radians); break;  // in the xy plane
    case Variant::rotate_yz: o.transform = rotation(0, rotation_radians); break;  // in the yz plane
    case Variant::scale_xy: o.transform = std::array<double, 9>{stretch, 0, 0, 0, squeeze, 0, 0, 0, 1}; break;
    case Variant::scale_yz: o.transform = std::array<double, 9>{1, 0, 0, 0, stretch, 0, 0, 0, squeeze}; break;
    case Variant::keep75: o.keep_fraction = 0.75; break;
    case Variant::keep50: o.keep_fraction = 0.50; break;
    case Variant::keep25: o.keep_fraction = 0.25; break;
  }
  return o;
}

std::vector<Expected<Features>> extract_all(std::span<const ExtractJob> jobs, const ExtractOptions& options) {
  std::vector<Expected<Features>> results(jobs.size(), make_error(ErrorCode::internal_error, "not extracted"));
  if (options.cache_dir) {
    std::error_code ec;
    fs::create_directories(*options.cache_dir, ec);
  }
  ExtractOptions per_file = options;
  // Files in parallel already fill the cores; per-point threads would only contend.
  if (options.jobs > 1 && per_file.analyze.descriptor.threads == 0) per_file.analyze.descriptor.threads = 1;
  {
    ProgressBar progress(options.progress_label, jobs.size(), !options.progress_label.empty());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < jobs.size();) {
        try {
          results[i] = extract_one(jobs[i], per_file);
        } catch (const std::exception& e) {
          // A placeholder or a bug deep inside must not take the other files down.
          results[i] = make_error(ErrorCode::internal_error, e.what());
        }
        progress.advance();
      }
    };
    const unsigned threads = std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(jobs.size())));
    std::vector<std::jthread> workers;
    for (unsigned t = 1; t < threads; ++t) workers.emplace_back(work);
    work();
  }  // joins the workers and closes the progress line before the results leave
  return results;
}

std::string refusal_line(const std::filesystem::path& file, const Error& error) {
  return file.string() + ": " + std::string(to_string(error.code)) + ": " + error.message;
}

}  // namespace topomatch::cli

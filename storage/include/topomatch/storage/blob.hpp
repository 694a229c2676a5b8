// Compact, versioned, little-endian byte encodings of the values storage keeps:
// the topological Descriptor, its matching-ready Signature, the D2 histogram
// and the MeshReport. Used for the SQLite blobs and for the evaluation cache.
//
// Every blob starts with a 4-byte magic naming its kind and a u32 blob layout
// version, followed by the value's fields in a fixed order (integers and IEEE
// doubles/floats little-endian, strings and arrays as u32 count + items). The
// decoders are safe on untrusted bytes: they check magic, version, every size
// against the bytes left and the limits below, and that every number is
// finite; anything else is ErrorCode::corrupt_record, never a crash or a huge
// allocation.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/model/mesh_report.hpp"
#include "topomatch/match/model_similarity.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace topomatch::storage {

/// Layout version of each blob kind, written after the magic; bumped when the
/// byte layout changes (not when the descriptor's meaning changes: that is
/// Descriptor::format_version, which is stored inside the blob).
inline constexpr std::uint32_t blob_layout_version = 1;

/// Upper bounds the decoders enforce, so that a corrupt count cannot make them
/// allocate gigabytes. Far above anything extraction produces.
inline constexpr std::uint32_t max_blob_points = 100'000;    ///< topological points per descriptor
inline constexpr std::uint32_t max_blob_bands = 4'096;       ///< curvature bands per point
inline constexpr std::uint32_t max_blob_bins = 1u << 20;     ///< D2 histogram bins
inline constexpr std::uint32_t max_blob_string = 1u << 16;   ///< bytes of one stored string
inline constexpr std::uint32_t max_blob_strings = 10'000;    ///< warnings, timings

/// The descriptor as bytes: format_version, options, the embedded mesh report,
/// diameter, g_min/g_max/g_evaluations, the points (kind, vertex, position,
/// g_norm, curvature) and the stage timings. decode(encode(d)) == d field by field.
std::string encode_descriptor(const Descriptor& descriptor);
/// Validates and decodes a blob from encode_descriptor. Errors: corrupt_record
/// (wrong magic, unknown layout version, truncated or trailing bytes, counts over
/// the limits, non-finite numbers, an unknown PointKind or GSumMode, a point
/// whose curvature size differs from options.bands).
Expected<Descriptor> decode_descriptor(std::span<const std::byte> bytes);
Expected<Descriptor> decode_descriptor(std::string_view bytes);

/// Bytes of a descriptor blob's head (magic, layout, format_version and the
/// options): what decode_descriptor_options needs, so that the options of a
/// whole collection are read without decoding the points.
inline constexpr std::size_t descriptor_options_head_bytes = 38;
/// The DescriptorOptions of a blob from encode_descriptor, from its first
/// descriptor_options_head_bytes (more are ignored). Errors: corrupt_record
/// (as decode_descriptor, for the head).
Expected<DescriptorOptions> decode_descriptor_options(std::string_view head);

/// The D2 histogram as bytes: format_version, then the bins as float32.
std::string encode_d2(const D2Descriptor& descriptor);
/// Errors: corrupt_record (as above; also an empty histogram).
Expected<D2Descriptor> decode_d2(std::span<const std::byte> bytes);
Expected<D2Descriptor> decode_d2(std::string_view bytes);

/// The Signature (similarity.hpp) as bytes, so that the ranking snapshot loads
/// without re-deriving it from the full descriptor: bands, both float arrays,
/// both point-index arrays.
std::string encode_signature(const Signature& signature);
/// Errors: corrupt_record (as above; also float arrays whose size is not
/// (1 + bands) times the matching index array's).
Expected<Signature> decode_signature(std::span<const std::byte> bytes);
Expected<Signature> decode_signature(std::string_view bytes);

/// The spectral descriptor as bytes: format_version, options, counts, the
/// eigenvalues, the HKS quantiles and the point signatures as float32.
std::string encode_spectral(const SpectralDescriptor& descriptor);
/// Errors: corrupt_record (as above; also a non-positive eigenvalue or a
/// quantile count other than the distribution's).
Expected<SpectralDescriptor> decode_spectral(std::span<const std::byte> bytes);
Expected<SpectralDescriptor> decode_spectral(std::string_view bytes);

/// Bytes of a spectral blob's head (magic, layout, format_version, options).
inline constexpr std::size_t spectral_options_head_bytes = 28;
/// The SpectralOptions of a blob from encode_spectral, from its first
/// spectral_options_head_bytes. Errors: corrupt_record.
Expected<SpectralOptions> decode_spectral_options(std::string_view head);

/// The SpectralSignature (spectral_similarity.hpp), what the snapshot loads.
std::string encode_spectral_signature(const SpectralSignature& signature);
/// Errors: corrupt_record (as above; also point float arrays whose size is
/// not 9 per point index).
Expected<SpectralSignature> decode_spectral_signature(std::span<const std::byte> bytes);
Expected<SpectralSignature> decode_spectral_signature(std::string_view bytes);

/// ShapeDNA: format_version and the eigenvalues as float32.
std::string encode_shapedna(const ShapeDnaDescriptor& descriptor);
/// Errors: corrupt_record (as above; also no eigenvalue, or more than 30).
Expected<ShapeDnaDescriptor> decode_shapedna(std::span<const std::byte> bytes);
Expected<ShapeDnaDescriptor> decode_shapedna(std::string_view bytes);

/// The mesh report as bytes (every field, warnings included).
std::string encode_mesh_report(const MeshReport& report);
/// Errors: corrupt_record (as above; also an unknown MeshFormat).
Expected<MeshReport> decode_mesh_report(std::span<const std::byte> bytes);
Expected<MeshReport> decode_mesh_report(std::string_view bytes);

}  // namespace topomatch::storage

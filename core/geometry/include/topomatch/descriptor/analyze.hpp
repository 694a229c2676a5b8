// Bytes to everything the service stores about a model, in one parse: the mesh
// report, the topological points, the spectral descriptor and the two
// baselines (an Analysis, model/analysis.hpp). Plain header: this is what
// api/, eval/ and the CLI call.
#pragma once

#include "topomatch/model/analysis.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/base/execution.hpp"
#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <array>
#include <cstdint>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>

namespace topomatch {

/// Surfaces below this many vertices (four per eigenpair the spectral method
/// keeps) are refined towards default_refine_vertices (docs/mesh-input.md
/// says where they were chosen).
inline constexpr std::uint32_t default_refine_below = 240;
inline constexpr std::uint32_t default_refine_vertices = 2000;

struct AnalyzeOptions {
  ReadOptions read;
  DescriptorOptions descriptor;  ///< the topological points (made always: the spectral method signs them too)
  SpectralOptions spectral;
  D2Options d2;
  bool with_spectral = true;     ///< make the spectral method's descriptor
  bool with_shapedna = true;     ///< make the ShapeDNA baseline's
  bool with_d2 = true;           ///< make the D2 baseline's
  /// Variants for the paper's robustness protocol (section 5), applied after
  /// reading and before describing: a row-major 3x3 linear map of every vertex
  /// (mesh_ops.hpp `transformed`), then an edge-collapse decimation keeping
  /// about `keep_fraction` of the vertices (`decimated`, when < 1). For a
  /// variant the report (and the descriptor's copy of it) measures the variant:
  /// vertices, faces, edges, boundary loops, genus, bounding box and area are
  /// those of the mesh described, while format, input sizes and repair counts
  /// stay those of the file as read, and a warning says which variant it is.
  std::optional<Matrix3> transform;
  double keep_fraction = 1.0;
  /// Then, when not 0, isotropic remeshing to this many times the mean edge
  /// length (`remeshed`): an invariance variant, not one of the paper's.
  double remesh_edge_factor = 0.0;
  /// A surface of fewer vertices than this (as read, wrapped or a variant)
  /// is refined to refine_vertices before it is described (`refined`), so
  /// that no mesh is too coarse for any method. 0: never.
  std::uint32_t refine_below = default_refine_below;
  std::uint32_t refine_vertices = default_refine_vertices;
};

/// `base` making only the points and what `method` compares.
AnalyzeOptions analyze_options_for(Method method, AnalyzeOptions base);

/// read_mesh + (variant: transform, decimation, remeshing) + describe + describe_spectral + describe_shapedna
/// + describe_d2, as options ask. Errors: those of read_mesh, decimated and
/// remeshed and the describe functions; bad_parameter for keep_fraction
/// outside (0, 1]. `execution` is describe()'s; its budget, if any, is
/// checked after reading and between the descriptors too (budget_exceeded).
Expected<Analysis> analyze(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                           const AnalyzeOptions& options = {}, const Execution& execution = {});
Expected<Analysis> analyze_file(const std::filesystem::path& path, const AnalyzeOptions& options = {},
                                const Execution& execution = {});

}  // namespace topomatch

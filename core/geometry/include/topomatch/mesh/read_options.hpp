// Limits and switches for mesh input; plain header, usable from every layer.
#pragma once

#include <cstdint>

namespace topomatch {

class CpuBudget;

struct ReadOptions {
  std::uint64_t max_bytes = 256ull << 20;    ///< input size limit (256 MiB)
  std::uint64_t max_vertices = 2'000'000;    ///< vertex limit, as read and after repair
  std::uint64_t max_faces = 2'000'000;       ///< face limit, as read and after repair
  bool keep_largest_component = true;        ///< false: refuse meshes with several components
  /// A model that is not one connected 2-manifold (several parts, or edges
  /// shared by more than two faces) is described by a watertight wrap of all
  /// of it (docs/mesh-input.md). false: by its largest part, as repaired.
  bool wrap_parts = true;
  /// Keep every part as repaired, neither wrapped nor dropped: the copy the
  /// web page draws (display_mesh).
  bool keep_parts = false;
  /// More vertices than this once parsed and triangulated: simplified to this
  /// many (meshoptimizer's edge collapse) before the repairs, with a warning
  /// in the report. 0: never. The server's queries use it (max_query_vertices
  /// are read, query_simplify_vertices extracted).
  std::uint64_t simplify_above = 0;
  /// Checked between the reader's steps (parsing, simplifying, repairing):
  /// budget_exceeded once it is used up. nullptr: no limit.
  const CpuBudget* budget = nullptr;
};

}  // namespace topomatch

// `topomatch describe MESH`: the topological-point descriptor of one mesh.
#pragma once

#include "topomatch/base/execution.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <filesystem>

namespace topomatch::cli {

struct DescribeArgs {
  std::filesystem::path mesh;
  std::filesystem::path export_ply;  ///< empty: no point file
  bool json = false;
  DescriptorOptions descriptor;
  Execution execution;
  ReadOptions read;
};

/// 0 with the descriptor on stdout (text, or JSON with `json`: the points
/// with their spectral signatures, and the spectral descriptor); 1 after a
/// refusal line when the mesh is refused or no descriptor can be computed.
int run_describe(const DescribeArgs& args);

}  // namespace topomatch::cli

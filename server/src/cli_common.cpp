#include "cli_common.hpp"

#include "commands.hpp"
#include "topomatch/check_mesh.hpp"

#include <algorithm>
#include <iostream>
#include <string>

namespace topomatch::cli {

int refuse(const std::filesystem::path& input, const Error& error) {
  std::string message = error.message;
  std::replace(message.begin(), message.end(), '\n', ' ');
  std::replace(message.begin(), message.end(), '\r', ' ');
  std::cerr << "topomatch: " << input.string() << ": " << to_string(error.code) << ": " << message << std::endl;
  exit_code() = 1;
  return 1;
}

std::optional<MeshReport> check_mesh_or_refuse(const std::filesystem::path& path, const ReadOptions& options) {
  return value_or_refuse(path, check_mesh_file(path, options));
}

void add_read_options(CLI::App& command, ReadOptions& options) {
  command.add_option("--max-bytes", options.max_bytes, "refuse inputs larger than this many bytes")
      ->capture_default_str();
  command.add_option("--max-vertices", options.max_vertices, "refuse meshes with more vertices, as read or after repair")
      ->capture_default_str();
  command.add_option("--max-faces", options.max_faces, "refuse meshes with more faces, as read or after repair")
      ->capture_default_str();
  command.add_flag_callback(
      "--single-component", [&options] { options.keep_largest_component = false; },
      "refuse meshes with several connected components instead of keeping the largest");
}

void add_descriptor_options(CLI::App& command, DescriptorOptions& options) {
  command.add_flag_callback(
      "--plain-lsd", [&options] { options.depth_first_check = false; },
      "plain Level Set Diagram, without the depth-first check (Table 3)");
  command.add_option("--bands", options.bands, "n, the dimension of the curvature vector V(t)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command.add_option("--min-branch-length", options.min_branch_length,
                     "depth-first check: a protrusion must reach this fraction of the diameter beyond its saddle")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command.add_option("--min-branch-area", options.min_branch_area,
                     "depth-first check: and hold this fraction of the surface area")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

void add_match_options(CLI::App& command, MatchOptions& options) {
  command.add_option("--wt", options.wt, "W_t: weight of G_norm against curvature in Sim_tp")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command.add_option("--ws", options.ws, "W_s: weight of saddles against maxima in Sim_model")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

}  // namespace topomatch::cli

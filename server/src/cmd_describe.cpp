// `topomatch describe MESH [--json] [--plain-lsd] [--bands N] [--exact-gsum]
// [--export points.ply]`: the topological-point descriptor of one mesh
// (issue 3). Exit 0 with the descriptor, 1 with one line on stderr when the
// mesh is refused or no descriptor can be computed.
#include "cli_common.hpp"
#include "commands.hpp"
#include "topomatch/analyze.hpp"
#include "topomatch/api/json_descriptor.hpp"
#include "topomatch/export_points.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <memory>

namespace topomatch::cli {
namespace {

struct DescribeArgs {
  std::filesystem::path mesh;
  std::filesystem::path export_ply;
  bool json = false;
  bool plain_lsd = false;
  bool exact_gsum = false;
  DescriptorOptions descriptor;
  ReadOptions read;
};

void print_text(const std::filesystem::path& path, const Descriptor& d) {
  std::cout << path.string() << ": " << d.count(PointKind::maximum) << " local maximum points, " << d.count(PointKind::saddle)
            << " saddles (" << (d.options.depth_first_check ? "depth-first check" : "plain LSD") << ")\n"
            << "  diameter " << d.diameter << ", G range [" << d.g_min << ", " << d.g_max << "] from " << d.g_evaluations
            << " geodesic sums\n";
  for (const auto& p : d.points) {
    std::cout << "  " << std::setw(7) << to_string(p.kind) << "  vertex " << std::setw(7) << p.vertex << "  g_norm " << std::fixed
              << std::setprecision(3) << p.g_norm << std::defaultfloat << "  at [" << p.position[0] << ", " << p.position[1] << ", "
              << p.position[2] << "]\n";
  }
  std::cout << "  timings (ms):";
  for (const auto& t : d.timings) std::cout << ' ' << t.stage << ' ' << std::fixed << std::setprecision(1) << t.ms;
  std::cout << std::defaultfloat << '\n';
}

}  // namespace

void add_describe_command(CLI::App& app) {
  auto args = std::make_shared<DescribeArgs>();
  auto* cmd = app.add_subcommand("describe", "extract the topological-point descriptor of a mesh (paper section 3)");
  cmd->add_option("mesh", args->mesh, "mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd->add_flag("--json", args->json, "print the descriptor as one JSON object");
  cmd->add_flag("--plain-lsd", args->plain_lsd, "plain Level Set Diagram, without the depth-first check (Table 3)");
  cmd->add_option("--bands", args->descriptor.bands, "n, the dimension of the curvature vector V(t)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--exact-gsum", args->exact_gsum, "min and max of G over every vertex (slow; for checking)");
  cmd->add_option("--min-branch-length", args->descriptor.min_branch_length,
                  "depth-first check: a protrusion must reach this fraction of the diameter beyond its saddle")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--min-branch-area", args->descriptor.min_branch_area,
                  "depth-first check: and hold this fraction of the surface area")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--threads", args->descriptor.threads, "worker threads; 0 = one below 20k vertices, else all cores up to 8")->capture_default_str();
  cmd->add_option("--export", args->export_ply, "also write the vertices as a coloured PLY point set (red maxima, blue saddles)");
  add_read_options(*cmd, args->read);
  cmd->callback([args] {
    AnalyzeOptions options;
    options.read = args->read;
    options.descriptor = args->descriptor;
    options.descriptor.depth_first_check = !args->plain_lsd;
    if (args->exact_gsum) options.descriptor.g_sum = GSumMode::exact;
    options.with_d2 = false;
    auto analysis = value_or_refuse(args->mesh, analyze_file(args->mesh, options));
    if (!analysis) return;
    const Descriptor& d = analysis->topo;
    if (!args->export_ply.empty()) {
      if (auto written = write_points_ply(args->mesh, args->read, d, args->export_ply); !written) {
        refuse(args->export_ply, written.error());
        return;
      }
    }
    if (args->json) {
      std::cout << nlohmann::json(d).dump(2) << "\n";
    } else {
      print_text(args->mesh, d);
    }
    exit_code() = 0;
  });
}

}  // namespace topomatch::cli

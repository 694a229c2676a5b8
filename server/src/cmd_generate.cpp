// `topomatch generate`: write a generated shape with known topology and its
// ground truth (issue 2). Numbers are parsed here rather than by CLI11 so that
// every bad value is refused the same way: exit 1 and one line on stderr.
#include "cli_common.hpp"
#include "commands.hpp"
#include "topomatch/mesh_report.hpp"
#include "topomatch/shape_options.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace topomatch::cli {
namespace {

struct GenerateArgs {
  std::string shape = "creature";
  std::string limbs = "4";
  std::string species = "0";
  std::string pose = "0";
  std::string vertices = "5000";
  std::string seed = "0";
  std::filesystem::path output;
  std::filesystem::path truth;
};

/// The whole of `text` as an integer of type T, or nullopt.
template <class T>
std::optional<T> parsed_integer(const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

Expected<ShapeOptions> shape_options(const GenerateArgs& args) {
  ShapeOptions options;
  const auto kind = shape_kind_from_name(args.shape);
  if (!kind)
    return make_error(ErrorCode::bad_parameter, "unknown shape '" + args.shape +
                                                    "' (use sphere, ellipsoid, torus, double_torus or creature)");
  options.kind = *kind;
  const auto limbs = parsed_integer<int>(args.limbs);
  const auto species = parsed_integer<int>(args.species);
  const auto pose = parsed_integer<int>(args.pose);
  const auto vertices = parsed_integer<std::size_t>(args.vertices);
  const auto seed = parsed_integer<std::uint64_t>(args.seed);
  if (!limbs) return make_error(ErrorCode::bad_parameter, "--limbs '" + args.limbs + "' is not an integer");
  if (!species) return make_error(ErrorCode::bad_parameter, "--species '" + args.species + "' is not an integer");
  if (!pose) return make_error(ErrorCode::bad_parameter, "--pose '" + args.pose + "' is not an integer");
  if (!vertices)
    return make_error(ErrorCode::bad_parameter, "--vertices '" + args.vertices + "' is not a non-negative integer");
  if (!seed) return make_error(ErrorCode::bad_parameter, "--seed '" + args.seed + "' is not a non-negative integer");
  options.limbs = *limbs;
  options.species = *species;
  options.pose = *pose;
  options.target_vertices = *vertices;
  options.seed = *seed;
  if (args.output.empty()) return make_error(ErrorCode::bad_parameter, "no output file (give -o OUT.off)");
  // Checked before meshing so that a typo costs no generation time.
  if (!mesh_format_from_name(args.output.extension().string()))
    return make_error(ErrorCode::bad_parameter, args.output.string() + ": unknown mesh extension '" +
                                                    args.output.extension().string() + "' (use .off, .obj, .ply or .stl)");
  return options;
}

nlohmann::json feature_json(const FeaturePoint& p) {
  nlohmann::json j{{"position", {p.position[0], p.position[1], p.position[2]}},
                   {"vertex", p.vertex},
                   {"limb", p.limb},
                   {"limb_length", p.limb_length}};
  if (!p.fillet.empty()) j["fillet"] = p.fillet;
  return j;
}

nlohmann::json truth_json(const ShapeOptions& o, const ShapeTruth& truth) {
  const bool creature = o.kind == ShapeKind::creature;
  nlohmann::json tips = nlohmann::json::array();
  for (const FeaturePoint& p : truth.tips) tips.push_back(feature_json(p));
  nlohmann::json junctions = nlohmann::json::array();
  for (const FeaturePoint& p : truth.junctions) junctions.push_back(feature_json(p));
  return {{"shape", std::string(to_string(o.kind))},
          {"limbs", creature ? o.limbs : 0},
          {"species", creature ? o.species : 0},
          {"pose", creature ? o.pose : 0},
          {"seed", o.seed},
          {"target_vertices", o.target_vertices},
          {"vertices", truth.vertices},
          {"faces", truth.faces},
          {"genus", truth.genus},
          {"tips", std::move(tips)},
          {"junctions", std::move(junctions)}};
}

Expected<void> write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return make_error(ErrorCode::io_error, path.string() + ": cannot open for writing");
  file << text;
  file.close();
  if (!file) return make_error(ErrorCode::io_error, path.string() + ": write failed");
  return {};
}

void run_generate(const GenerateArgs& args) {
  const std::filesystem::path context = "generate";
  const auto options = shape_options(args);
  if (!options) {
    refuse(context, options.error());
    return;
  }
  const auto truth = write_generated_shape(*options, args.output);
  if (!truth) {
    refuse(truth.error().code == ErrorCode::io_error ? args.output : context, truth.error());
    return;
  }
  if (!args.truth.empty()) {
    if (auto written = write_text(args.truth, truth_json(*options, *truth).dump(2) + "\n"); !written) {
      refuse(args.truth, written.error());
      return;
    }
  }
  std::cout << "wrote " << args.output.string() << ": " << to_string(options->kind);
  if (options->kind == ShapeKind::creature)
    std::cout << ", " << options->limbs << " limbs, species " << options->species << ", pose " << options->pose;
  std::cout << ", " << truth->vertices << " vertices, " << truth->faces << " faces, genus " << truth->genus << "\n";
  exit_code() = 0;
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand("generate", "write a generated shape with known topology and feature points");
  cmd->add_option("--shape", args->shape, "sphere, ellipsoid, torus, double_torus or creature")
      ->capture_default_str();
  cmd->add_option("--limbs", args->limbs, "creature: number of limbs, 1..8")->capture_default_str();
  cmd->add_option("--species", args->species, "creature: limb length/thickness family, 0..5")
      ->capture_default_str();
  cmd->add_option("--pose", args->pose, "creature: joint angles, any integer")->capture_default_str();
  cmd->add_option("--vertices", args->vertices, "target vertex count (within 10%), 500..2000000")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "extra variation; equal options give equal files")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "mesh file to write (.off, .obj, .ply, .stl)");
  cmd->add_option("--truth", args->truth, "also write the ground truth (tips, junctions, genus) as JSON");
  cmd->callback([args] { run_generate(*args); });
}

}  // namespace topomatch::cli

#include "generate.hpp"

#include "app/refuse.hpp"
#include "topomatch/base/write_file.hpp"
#include "topomatch/model/mesh_format.hpp"
#include "topomatch/shapes/write_generated_shape.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdint>
#include <iostream>
#include <optional>

namespace topomatch::cli {
namespace {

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

}  // namespace

int run_generate(const GenerateArgs& args) {
  const std::filesystem::path context = "generate";
  const auto options = shape_options(args);
  if (!options) return refuse(context, options.error());
  const auto truth = write_generated_shape(*options, args.output);
  if (!truth) return refuse(truth.error().code == ErrorCode::io_error ? args.output : context, truth.error());
  if (!args.truth.empty()) {
    if (auto written = write_file(args.truth, truth_json(*options, *truth).dump(2) + "\n"); !written)
      return refuse(args.truth, written.error());
  }
  std::cout << "wrote " << args.output.string() << ": " << to_string(options->kind);
  if (options->kind == ShapeKind::creature)
    std::cout << ", " << options->limbs << " limbs, species " << options->species << ", pose " << options->pose;
  std::cout << ", " << truth->vertices << " vertices, " << truth->faces << " faces, genus " << truth->genus << "\n";
  return 0;
}

}  // namespace topomatch::cli

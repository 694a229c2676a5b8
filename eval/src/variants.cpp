#include "topomatch/eval/variants.hpp"

#include "topomatch/mesh/matrix3.hpp"

#include <numbers>

namespace topomatch::eval {
namespace {

constexpr double rotation_radians = std::numbers::pi / 4;
constexpr double stretch = 1.5, squeeze = 0.75;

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
    case Variant::scale3: return "scale3";
    case Variant::remesh: return "remesh";
  }
  return "original";
}

std::optional<Variant> variant_from_name(std::string_view name) noexcept {
  for (const Variant v : every_variant)
    if (name == to_string(v)) return v;
  return std::nullopt;
}

AnalyzeOptions variant_options(AnalyzeOptions o, Variant variant) {
  switch (variant) {
    case Variant::original: break;
    case Variant::rotate_xy: o.transform = rotation_matrix(2, rotation_radians); break;  // in the xy plane
    case Variant::rotate_yz: o.transform = rotation_matrix(0, rotation_radians); break;  // in the yz plane
    case Variant::scale_xy: o.transform = scaling_matrix(stretch, squeeze, 1); break;
    case Variant::scale_yz: o.transform = scaling_matrix(1, stretch, squeeze); break;
    case Variant::keep75: o.keep_fraction = 0.75; break;
    case Variant::keep50: o.keep_fraction = 0.50; break;
    case Variant::keep25: o.keep_fraction = 0.25; break;
    case Variant::scale3: o.transform = scaling_matrix(3, 3, 3); break;
    case Variant::remesh: o.remesh_edge_factor = 1.0; break;
  }
  return o;
}

}  // namespace topomatch::eval

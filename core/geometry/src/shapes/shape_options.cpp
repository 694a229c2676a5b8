#include "topomatch/shapes/shape_options.hpp"

namespace topomatch {

std::string_view to_string(ShapeKind kind) noexcept {
  switch (kind) {
    case ShapeKind::sphere: return "sphere";
    case ShapeKind::ellipsoid: return "ellipsoid";
    case ShapeKind::torus: return "torus";
    case ShapeKind::double_torus: return "double_torus";
    case ShapeKind::creature: return "creature";
  }
  return "creature";
}

std::optional<ShapeKind> shape_kind_from_name(std::string_view name) noexcept {
  for (const ShapeKind kind : {ShapeKind::sphere, ShapeKind::ellipsoid, ShapeKind::torus,
                               ShapeKind::double_torus, ShapeKind::creature})
    if (name == to_string(kind)) return kind;
  if (name == "double-torus") return ShapeKind::double_torus;
  return std::nullopt;
}

}  // namespace topomatch

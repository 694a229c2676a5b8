#include "topomatch/shapes.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::string_view to_string(ShapeKind) noexcept { return "creature"; }
std::optional<ShapeKind> shape_kind_from_name(std::string_view) noexcept { return std::nullopt; }
Expected<GeneratedShape> generate_shape(const ShapeOptions&) { TOPOMATCH_TODO_IMPL("generate_shape"); }
Expected<ShapeTruth> write_generated_shape(const ShapeOptions&, const std::filesystem::path&) { TOPOMATCH_TODO_IMPL("write_generated_shape"); }
}  // namespace topomatch

// The variants of the paper's robustness protocol (section 5): each model
// plus two rotations, two non-uniform scalings and three decimations, each
// keeping its model's class. The paper gives no angles or factors; ours are
// in docs/evaluation.md. Two more, asked for by name only, measure what the
// paper's do not: a uniform scaling and a new tessellation.
#pragma once

#include "topomatch/descriptor/analyze.hpp"

#include <optional>
#include <string_view>

namespace topomatch::eval {

enum class Variant { original, rotate_xy, rotate_yz, scale_xy, scale_yz, keep75, keep50, keep25, scale3, remesh };
/// The original and the paper protocol's seven.
inline constexpr Variant all_variants[] = {Variant::original, Variant::rotate_xy, Variant::rotate_yz,
                                           Variant::scale_xy, Variant::scale_yz,  Variant::keep75,
                                           Variant::keep50,   Variant::keep25};
/// Every variant there is: the paper's and the invariance ones.
inline constexpr Variant every_variant[] = {Variant::original, Variant::rotate_xy, Variant::rotate_yz, Variant::scale_xy,
                                            Variant::scale_yz,  Variant::keep75,    Variant::keep50,    Variant::keep25,
                                            Variant::scale3,    Variant::remesh};

/// "original", "rotate_xy", ... as used in cache keys and outputs.
std::string_view to_string(Variant variant) noexcept;
/// The variant of that name; nullopt when there is none.
std::optional<Variant> variant_from_name(std::string_view name) noexcept;

/// `base` with the variant's transform or decimation set.
AnalyzeOptions variant_options(AnalyzeOptions base, Variant variant);

}  // namespace topomatch::eval

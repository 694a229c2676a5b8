// Comparing two ShapeDNA descriptors (the baseline of Reuter et al. 2006).
#pragma once

#include "topomatch/model/spectral_descriptor.hpp"

#include <span>

namespace topomatch {

/// Reuter's comparison: sqrt(sum_i ((a_i - b_i) / i)^2) over the eigenvalues
/// both have, i counted from 1.
double shapedna_distance(std::span<const float> a, std::span<const float> b);

/// The median ShapeDNA distance between two TOSCA models: the scale of
/// shapedna_similarity (docs/evaluation.md).
inline constexpr double shapedna_scale = 7.835;

/// exp(-shapedna_distance / shapedna_scale), in (0, 1], so that higher is
/// more similar like every other method's score.
double shapedna_similarity(const ShapeDnaDescriptor& a, const ShapeDnaDescriptor& b);

}  // namespace topomatch

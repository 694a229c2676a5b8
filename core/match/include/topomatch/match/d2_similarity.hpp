// Comparing two D2 shape distributions.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"

namespace topomatch {

/// L1 distance between two histograms of equal size, in [0, 2].
double d2_distance(const D2Descriptor& a, const D2Descriptor& b);
/// 1 - d2_distance / 2, in [0, 1], so that higher is more similar like Sim_model.
double d2_similarity(const D2Descriptor& a, const D2Descriptor& b);

}  // namespace topomatch

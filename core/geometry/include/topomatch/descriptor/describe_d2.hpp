// The D2 shape distribution (Osada et al. 2001), the paper's baseline (Fig. 4).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// Histogram of distances between area-weighted random surface point pairs,
/// normalized for scale (distances over their mean; bins span [0, 4) means,
/// longer ones land in the last bin); deterministic for a given options.seed
/// on every platform. Errors: bad_parameter (options.bins or options.pairs is
/// 0), descriptor_failed (no triangle of positive area).
Expected<D2Descriptor> describe_d2(const Mesh& mesh, const D2Options& options = {});

}  // namespace topomatch

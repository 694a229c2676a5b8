// What analyze() makes of one model (descriptor/analyze.hpp): its mesh report,
// topological points, spectral descriptor and the two baselines', with the
// time each took. A plain value, so that storage and the index can take one
// without seeing the geometry that made it.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/model/mesh_report.hpp"
#include "topomatch/model/spectral_descriptor.hpp"

#include <optional>

namespace topomatch {

struct Analysis {
  MeshReport report;
  Descriptor topo;
  std::optional<SpectralDescriptor> spectral;
  std::optional<ShapeDnaDescriptor> shapedna;
  std::optional<D2Descriptor> d2;
  double read_ms = 0.0;      ///< parsing and repair
  double describe_ms = 0.0;  ///< the topological descriptor (its stages are in topo.timings)
  double spectral_ms = 0.0;  ///< the spectral descriptor (0 without with_spectral)
  double shapedna_ms = 0.0;  ///< ShapeDNA (0 without with_shapedna)
  double d2_ms = 0.0;        ///< the D2 histogram (0 without with_d2)
  double total_ms = 0.0;     ///< everything
};

}  // namespace topomatch

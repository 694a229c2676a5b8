// The spectral descriptors of a mesh: topomatch's default method and the
// ShapeDNA baseline (docs/method.md, "The spectral method").
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// The spectral descriptor of `mesh` (from read_mesh), with a signature for
/// each topological point of `topo` (describe() of the same mesh). The
/// eigenpairs come from a copy of the mesh in its canonical frame,
/// simplified to options.coarse_vertices, with the intrinsic Delaunay
/// cotangent Laplacian of its mollified lengths and lumped mass; a point's
/// ball is measured along the edges of the mesh itself, and each of its
/// vertices takes the heat kernel signature of the copy's vertex nearest to
/// it along those edges. Every number is finite. Errors: those of
/// laplace_spectrum, bad_parameter (eigenpairs below 30 or above 500,
/// coarse_vertices below 100, a point vertex outside the mesh).
Expected<SpectralDescriptor> describe_spectral(const Mesh& mesh, const Descriptor& topo, const SpectralOptions& options = {});

/// ShapeDNA as Reuter et al. define it (our baseline): the first 30 non-zero
/// eigenvalues of the plain cotangent Laplacian (lengths mollified, no edge
/// flips) with lumped mass on the whole mesh scaled to unit area. Errors:
/// those of laplace_spectrum.
Expected<ShapeDnaDescriptor> describe_shapedna(const Mesh& mesh);

}  // namespace topomatch

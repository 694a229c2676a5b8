#include "topomatch/mesh_ops.hpp"
#include "not_implemented.hpp"

namespace topomatch {
Matrix3 rotation_matrix(int, double) { TOPOMATCH_TODO_IMPL("rotation_matrix"); }
Matrix3 scaling_matrix(double, double, double) { TOPOMATCH_TODO_IMPL("scaling_matrix"); }
Mesh transformed(const Mesh&, const Matrix3&) { TOPOMATCH_TODO_IMPL("transformed"); }
Expected<Mesh> decimated(const Mesh&, double) { TOPOMATCH_TODO_IMPL("decimated"); }
}  // namespace topomatch

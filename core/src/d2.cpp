#include "topomatch/d2.hpp"
#include "not_implemented.hpp"

namespace topomatch {
Expected<D2Descriptor> d2_descriptor(const Mesh&, const D2Options&) { TOPOMATCH_TODO_IMPL("d2_descriptor"); }
double d2_distance(const D2Descriptor&, const D2Descriptor&) { TOPOMATCH_TODO_IMPL("d2_distance"); }
double d2_similarity(const D2Descriptor&, const D2Descriptor&) { TOPOMATCH_TODO_IMPL("d2_similarity"); }
}  // namespace topomatch

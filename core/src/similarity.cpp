#include "topomatch/similarity.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::size_t Signature::memory_bytes() const noexcept { return 0; }
Signature signature(const Descriptor&) { TOPOMATCH_TODO_IMPL("signature"); }
ModelMatch model_similarity(const Signature&, const Signature&, const MatchOptions&, bool) { TOPOMATCH_TODO_IMPL("model_similarity"); }
}  // namespace topomatch

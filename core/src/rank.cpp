#include "topomatch/rank.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::vector<RankedHit> rank(const Signature&, std::span<const Signature>, const RankOptions&) { TOPOMATCH_TODO_IMPL("rank"); }
std::vector<RankedHit> rank_d2(const D2Descriptor&, std::span<const D2Descriptor>, const RankOptions&) { TOPOMATCH_TODO_IMPL("rank_d2"); }
}  // namespace topomatch

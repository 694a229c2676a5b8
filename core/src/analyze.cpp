#include "topomatch/analyze.hpp"
#include "not_implemented.hpp"

namespace topomatch {
Expected<Analysis> analyze(std::span<const std::byte>, std::optional<MeshFormat>, const AnalyzeOptions&) { TOPOMATCH_TODO_IMPL("analyze"); }
Expected<Analysis> analyze_file(const std::filesystem::path&, const AnalyzeOptions&) { TOPOMATCH_TODO_IMPL("analyze_file"); }
}  // namespace topomatch

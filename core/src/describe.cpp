#include "topomatch/describe.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::string_view to_string(PointKind kind) noexcept { return kind == PointKind::saddle ? "saddle" : "maximum"; }
std::size_t Descriptor::count(PointKind kind) const noexcept {
  std::size_t n = 0;
  for (const auto& p : points) n += p.kind == kind;
  return n;
}
Expected<Descriptor> describe(const Mesh&, const MeshReport&, const DescriptorOptions&) { TOPOMATCH_TODO_IMPL("describe"); }
}  // namespace topomatch

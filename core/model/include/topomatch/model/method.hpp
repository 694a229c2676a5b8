// The retrieval methods, by name: what a search, an evaluation or a stored
// descriptor is made with.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace topomatch {

enum class Method : std::uint8_t {
  spectral = 0,  ///< the default: the Laplace-Beltrami spectrum, the heat kernel signature's distribution, points matched on their signatures
  paper = 1,     ///< Tam, Lau & Ngo 2004: topological points, G_norm and curvature bands
  shapedna = 2,  ///< baseline: Reuter et al. 2006
  d2 = 3,        ///< baseline: Osada et al. 2001
};

inline constexpr Method default_method = Method::spectral;
inline constexpr std::array<Method, 4> all_methods{Method::spectral, Method::paper, Method::shapedna, Method::d2};

/// "spectral", "paper", "shapedna", "d2".
constexpr std::string_view to_string(Method method) noexcept {
  switch (method) {
    case Method::spectral: return "spectral";
    case Method::paper: return "paper";
    case Method::shapedna: return "shapedna";
    case Method::d2: return "d2";
  }
  return "spectral";
}

/// The method of that name; "topo", the paper method's name before the
/// spectral method existed, is still understood. nullopt for anything else.
constexpr std::optional<Method> method_from_name(std::string_view name) noexcept {
  if (name == "topo") return Method::paper;
  for (const Method m : all_methods)
    if (name == to_string(m)) return m;
  return std::nullopt;
}

inline constexpr std::array<std::string_view, 4> spectral_terms{"spectrum", "shapedna", "hks", "shape"};
inline constexpr std::array<std::string_view, 2> paper_terms{"saddles", "maxima"};

/// A method's per-term scores, named by term_names (unused ones 0).
using TermScores = std::array<double, spectral_terms.size()>;

/// The names of a method's per-term scores (RankedHit::terms, in order).
constexpr std::span<const std::string_view> term_names(Method method) noexcept {
  switch (method) {
    case Method::spectral: return spectral_terms;
    case Method::paper: return paper_terms;
    case Method::shapedna:
    case Method::d2: return {};
  }
  return {};
}

}  // namespace topomatch

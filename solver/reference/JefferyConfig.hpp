#pragma once
// Configuration of the noise-free Jeffery reference (`granlc jeffery`, JefferyReference).
// Keys (flags / TOML / HDF5 /config attributes):
//   alpha       aspect ratio α ≥ 1 (spheroid, Bretherton β = (α²−1)/(α²+1))
//   quad-nodes  nodes per direction of the quadrature over the isotropic initial
//               orientations (0 = automatic: max(48, ⌈16 α⌉), capped at 4096)
//   strains     strain values γ at which the transient from the isotropic state is
//               reported (empty = no transient)
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::solver {

struct JefferyConfig {
  double alpha = 5.0;
  int quad_nodes = 0;
  std::vector<double> strains;

  static constexpr int kMaxQuadNodes = 4096;

  void describe(ParameterSet& ps) {
    ps.add("alpha", alpha, "1", "aspect ratio of the spheroids", Range::closed(1.0, 1e4));
    ps.add("quad-nodes", quad_nodes, "1",
           "quadrature nodes per direction over the isotropic initial orientations "
           "(0 = automatic, max(48, 16 alpha))",
           Range::closed(0.0, static_cast<double>(kMaxQuadNodes)));
    ps.add("strains", strains, "strain",
           "strains at which the transient from the isotropic state is reported "
           "(empty = none)",
           Range::nonnegative());
  }

  void validate() const {
    if (!std::isfinite(alpha) || alpha < 1.0) {
      throw ParameterError("alpha", ">= 1", fmt::format("{}", alpha));
    }
    if (quad_nodes < 0 || quad_nodes > kMaxQuadNodes) {
      throw ParameterError("quad-nodes", fmt::format("in [0, {}]", kMaxQuadNodes),
                           fmt::format("{}", quad_nodes));
    }
    for (const double g : strains) {
      if (!std::isfinite(g) || g < 0.0) {
        throw ParameterError("strains", "finite and >= 0", fmt::format("{}", g));
      }
    }
  }

  // The node count actually used.
  int resolvedQuadNodes() const {
    if (quad_nodes > 0) return quad_nodes;
    const double automatic = std::max(48.0, std::ceil(16.0 * alpha));
    return static_cast<int>(std::min(automatic, static_cast<double>(kMaxQuadNodes)));
  }
};

}  // namespace granlc::solver

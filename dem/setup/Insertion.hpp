#pragma once
// Placing the grains in the box (docs/model.md §3, protocol):
//   * random: uniformly random positions at the insertion packing fraction, overlaps
//     allowed (the authors' way), then relaxOverlaps() pushes them apart;
//   * sequential: random sequential insertion without overlap; it stalls near φ ≈ 0.3–0.38,
//     so a φ it cannot reach is refused with a ParameterError naming `phi-insert`.
// The box has the aspect L_x : L_y : L_z = 1 : 2√2 : 1 (docs/model.md §3) unless given.
#include <cstddef>
#include <random>

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

class Insertion {
 public:
  // Box lengths of the default aspect holding the grains at packing fraction phi.
  static Vec3 boxForPackingFraction(const Particles& p, double phi);
  // The same for the bounding spheres (radius = Particles::radius) of non-spherical grains:
  // their total volume / phi (insertion and relaxOverlaps work on bounding spheres,
  // docs/dem-shapes.md).
  static Vec3 boxForBoundingPackingFraction(const Particles& p, double phi);

  static void random(Particles& p, const LeesEdwardsBox& box, std::mt19937_64& rng);
  // maxAttempts per grain; throws ParameterError("phi-insert", …) when a grain cannot be placed.
  static void sequential(Particles& p, const LeesEdwardsBox& box, std::mt19937_64& rng,
                         std::size_t maxAttempts = 20000);

  struct RelaxResult {
    std::size_t iterations = 0;
    double maxOverlap = 0.0;  // largest remaining overlap (absolute length)
    bool converged = false;
  };
  // Soft push-off: each overlapping pair is pushed apart along its normal by a share of its
  // overlap (plus a small margin), displacements capped at 0.05 d per iteration, until the
  // largest overlap is below `tolerance` (Jacobi sweeps over a neighbour list; positions
  // only, velocities untouched; deterministic). Converges quickly well below jamming.
  static RelaxResult relaxOverlaps(Particles& p, const LeesEdwardsBox& box, double tolerance = 1e-4,
                                   std::size_t maxIterations = 20000);
};

}  // namespace granlc::dem

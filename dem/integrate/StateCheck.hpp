#pragma once
// StateCheck: the engine's guard against a blown-up state (docs/contract.md).
//
// A time step far above the contact time, or a corrupted start, makes forces, velocities and
// positions grow without bound within a few steps and then turn into inf/NaN; without a
// check such a run goes on for ever or reports NaN as a result. The check is cheap (O(N),
// no allocation) and runs at every neighbour-list rebuild and at every time-series sample,
// so a bad state is caught within one sampling interval. It fails when any position,
// velocity, angular velocity or orientation is not finite, or when a grain's peculiar
// displacement in one step, |v − γ̇ (y − L_y/2) e_x| dt, exceeds half the neighbour skin
// (then the neighbour list can miss contacts: the step is too large for the dynamics).
// Failure: NumericalError naming the grain and the quantity (DemSimulation adds the step;
// exit 3, and a periodic checkpoint written before is kept).

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

struct StateCheck {
  static void require(const Particles& p, const LeesEdwardsBox& box, double dt, double skin);
};

}  // namespace granlc::dem

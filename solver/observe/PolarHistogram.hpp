#pragma once
// Polar-angle distributions about the director (docs/model.md §1).
//
//   θ = arccos|u·n| ∈ [0, π/2]
//   f̄(θ): density per solid angle averaged over the azimuth about n (the paper's f(θ))
//   f̃(θ) = f̄(θ) sin θ / ∫₀^{π/2} f̄ sin θ dθ: the polar-angle pdf, per radian
//          (a normalised histogram of θ from samples is f̃ directly).
//
// A PolarDistribution is f̃ on bins: `edges` (radians, strictly increasing, bins + 1
// values inside [0, π/2]) and one density value per bin (per radian). Normalised means
// Σ f̃_i Δθ_i = 1. The default grid is 90 uniform bins on [0, π/2] (1° bins).
// HDF5 layout used by every granlc command: /distribution/theta_deg (bin centres, deg)
// and /distribution/f_tilde (per radian); the commands of this module also write
// /distribution/theta_edges_deg (bins + 1 edges), which readers use when present.
#include <Eigen/Dense>

#include <functional>
#include <string>
#include <vector>

namespace granlc::solver {

struct PolarDistribution {
  std::vector<double> edges;    // radians, strictly increasing, size bins() + 1
  std::vector<double> f_tilde;  // pdf per radian on each bin

  std::size_t bins() const { return f_tilde.size(); }
  std::vector<double> centres() const;     // radians
  std::vector<double> centresDeg() const;  // degrees
  std::vector<double> edgesDeg() const;
  std::vector<double> widths() const;      // Δθ_i, radians
  std::vector<double> masses() const;      // f̃_i Δθ_i
  double totalMass() const;                // Σ f̃_i Δθ_i

  // Sizes, finite values, strictly increasing edges inside [0, π/2] (1e-9 slack) and,
  // unless allowNegative, f̃ ≥ 0. Throws granlc::InputError prefixed with `context`.
  void validate(const std::string& context, bool allowNegative = false) const;
  // A copy scaled to unit total mass (InputError if the mass is not positive).
  PolarDistribution normalised(const std::string& context = "distribution") const;
};

// `bins` uniform bins on [lo, hi] (radians); bins >= 1.
std::vector<double> uniformPolarEdges(int bins = 90, double lo = 0.0, double hi = 1.5707963267948966);

// Normalised histogram of polar angles θ (radians, in [0, π/2]; values beyond the edges
// by more than 1e-9 are an InputError), optional non-negative weights (empty = equal).
PolarDistribution histogramPolar(const std::vector<double>& theta,
                                 const std::vector<double>& weights = {}, int bins = 90);
// The same from orientations u about the axis n: θ = arccos|u·n̂|.
PolarDistribution histogramPolar(const std::vector<Eigen::Vector3d>& u, const Eigen::Vector3d& n,
                                 const std::vector<double>& weights = {}, int bins = 90);

// Bin averages of f̃ from f̄(θ) (θ in radians): f̃_i = ∫_bin f̄ sin θ dθ / (Δθ_i · N), with
// N the same integral over all bins (= ∫₀^{π/2} f̄ sin θ dθ for a grid covering [0, π/2]).
// Gauss–Legendre with nodesPerBin nodes per bin. Negative f̄ values are kept, not clipped.
PolarDistribution polarFromFbar(const std::function<double(double)>& fbar,
                                const std::vector<double>& edges, int nodesPerBin = 8);
PolarDistribution polarFromFbar(const std::function<double(double)>& fbar, int bins = 90,
                                int nodesPerBin = 8);

// Bins given by their centres (degrees, strictly increasing, in [0, 90]) and densities:
// edges at the midpoints between centres, the outer edges half a spacing beyond the first
// and last centre, clipped to [0°, 90°]. Needs at least two bins.
PolarDistribution polarFromCentresDeg(const std::vector<double>& centresDeg,
                                      const std::vector<double>& density,
                                      const std::string& context = "distribution");

// Re-bin onto new edges by interpolating the cumulative distribution (piecewise linear,
// i.e. uniform density within each source bin; zero outside the source range) at the new
// edges. Mass inside the new range is conserved; the result is not renormalised.
PolarDistribution rebinPolar(const PolarDistribution& src, const std::vector<double>& edges);

}  // namespace granlc::solver

#pragma once
// The noise-free Jeffery reference: an ensemble of isolated spheroids of aspect ratio α in
// simple shear, started from an isotropic distribution (paper: grey line of Fig. 1b and of
// the SI biaxiality figure, solid lines of Fig. 2a; "as done in Talbot et al. 2024").
//
// Frame and units (docs/model.md §1, §2.3): x flow, y gradient, z vorticity, γ̇ = 1, time =
// strain γ. Each particle obeys
//     u̇ = M u − (u·M u) u,   M = Ω + β E,   β = (α² − 1)/(α² + 1),
// Ω = [[0, ½, 0], [−½, 0, 0], 0], E = [[0, ½, 0], [½, 0, 0], 0].
//
// Exact orbit map. The equation is the projection of the *linear* flow ṗ = M p onto the
// sphere, u = p/|p|. The flow–gradient block of M is [[0, a], [−b, 0]] with
// a = α²/(α²+1), b = 1/(α²+1), so M² = −ω0² on that block, ω0 = √(ab) = α/(α²+1), and
//     e^{Mγ} = [[cos ω0γ, α sin ω0γ, 0], [−sin(ω0γ)/α, cos ω0γ, 0], [0, 0, 1]].
// Writing u0 ∝ (R α cos ψ0, R sin ψ0, z0) gives u(γ) ∝ (R α cos ψ, R sin ψ, z0) with the
// phase ψ = ψ0 − ω0 γ advancing *uniformly* in strain. Every orbit (whatever its orbit
// constant) therefore has the same period T = 2π/ω0 = 2π(α + 1/α), and the azimuth
// ϑ = atan2(u_y, u_x) obeys tan ϑ = tan(ψ)/α, i.e. ϑ̇ = −(cos²ϑ + α² sin²ϑ)/(α²+1)
// = −½(1 − β cos 2ϑ) for every orbit (docs/model.md §4.5). Jeffery's orbit constant is
//     C = R/|z0| = √(x0²/α² + y0²)/|u0_z|,
// so that tan θ_z = C α /√(α² sin²ϑ + cos²ϑ) with θ_z the angle from the vorticity axis
// (C = ∞: tumbling in the flow–gradient plane; C = 0: log-rolling along z).
//
// Long-strain averages. Because all orbits share one period, an ensemble started from the
// isotropic state never dephases: its ⟨uu⟩(γ) is periodic (period T/2 for the head–tail
// symmetric moments) and has no steady state. The reference values are therefore the
// long-strain (time) average, which equals, for each particle, the average over one
// period of its orbit, weighted with the isotropic distribution of initial orientations:
//     ⟨X⟩ = ∫ dΩ0/(4π) (1/T) ∫₀^T X(u(γ; u0)) dγ.
// The average over one period is uniform in ψ and is done in closed form: with
// P = x0² + α² y0² + z0², Q = x0²/α² + y0² + z0² (a = √P, c = √Q),
//     ⟨u_x²⟩ = α²R²/(a(a+c)),  ⟨u_y²⟩ = R²/(c(a+c)),  ⟨u_z²⟩ = z0²/(ac),
//     ⟨u_x⁴⟩ = α⁴R⁴(2a+c)/(2a³(a+c)²), ⟨u_y⁴⟩ = R⁴(2c+a)/(2c³(a+c)²),
//     ⟨u_z⁴⟩ = z0⁴(a²+c²)/(2a³c³),
// and every off-diagonal orbit average vanishes (the orbit is symmetric under y → −y and
// z → −z), so the time-averaged Q is diagonal in the flow frame: η = 0 exactly, the
// director is the flow axis for α > 1, and r = |⟨u_y²⟩ − ⟨u_z²⟩|. The remaining average
// over u0 is a product Gauss–Legendre (in u0_x) × midpoint (in the azimuth about x)
// quadrature over one octant, exponentially convergent; nodes as JefferyConfig says.
// S4 = ⟨P4(u·n)⟩ about the director of the time-averaged Q (not a time average of
// instantaneous S4 values).
//
// Mean rotation. Three averages are reported because they differ off the plane:
//   omega_tilde        = −2 ⟨(u × u̇)_z⟩: the rotation of the axis, spin excluded — ω̃_axis
//                        of docs/model.md §1.5, the quantity the continuum solver reports
//                        (−2⟨(u × M u)_z⟩ = (1−β)⟨u_x²⟩ + (1+β)⟨u_y²⟩, a function of ⟨uu⟩)
//                        and the DEM measures as omega_tilde_axis. For α = 1 (rigid rotation with the
//                        vorticity) it is 2/3, not 1: an axis at polar angle θ_z from the
//                        vorticity has (u × u̇)_z = −½ sin²θ_z.
//   omega_tilde_body   = −2 ⟨ω_z⟩ with the spheroid's full angular velocity
//                        ω = ½∇×v + β u × (E u), which includes the spin about its own axis
//                        (ω·u)u = −½ u_z u; equals omega_tilde + ⟨u_z²⟩, and 1 at α = 1.
//   omega_tilde_inplane = 2α/(α²+1): the isolated particle tumbling in the flow–gradient
//                        plane (C = ∞), which is also −2 × the strain-averaged azimuthal
//                        rate ⟨dϑ/dγ⟩ of *every* orbit. This is the value of docs/model.md §1.5
//                        ("isolated Jeffery particle") and of the paper's Fig. 2a solid
//                        lines ("theoretical Jeffery prediction for an isolated particle");
//                        1 at α = 1.
// Transients (optional): Q(γ) of the ensemble started isotropic, exactly. With
// e^{Mγ} = U Σ Vᵀ (SVD) and u0 isotropic, u = U w with w = Σ v/|Σ v|, v isotropic: an
// angular central Gaussian whose second moments are diagonal in U,
//     ⟨w_i²⟩ = (1/3) R_D(1/λ_j, 1/λ_k, 1/λ_i),  λ = σ², λ1λ2λ3 = 1
// (Carlson's symmetric elliptic integral), and whose fourth moment along the director is a
// one-dimensional integral (done adaptively with GSL).
//
// Time-averaged density. The ensemble started isotropic has, at strain γ, the angular
// central Gaussian density f(u, γ) = |e^{−Mγ} u|^{−3}/(4π) (det e^{Mγ} = 1); e^{−Mγ} u runs
// through the orbit of u with uniform phase, so its long-strain average is
//     f_avg(u) = (1/(4π)) (1/2π) ∫₀^{2π} (P cos²ψ + Q sin²ψ)^{−3/2} dψ
// with P, Q of u as above (midpoint rule, spectrally accurate). Its polar distribution
// about the director (the flow axis) gives /distribution in `granlc jeffery`.
#include <Eigen/Dense>

#include <vector>

#include "solver/reference/JefferyConfig.hpp"
#include "stats/NematicTensor.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace granlc::solver {

// Moments of u over one period of the orbit through u0 (orbit-diagonal; see above).
struct JefferyOrbitMoments {
  Eigen::Vector3d second = Eigen::Vector3d::Zero();  // ⟨u_x²⟩, ⟨u_y²⟩, ⟨u_z²⟩
  Eigen::Vector3d fourth = Eigen::Vector3d::Zero();  // ⟨u_x⁴⟩, ⟨u_y⁴⟩, ⟨u_z⁴⟩
  double omega_z = 0.0;       // ⟨(u × u̇)_z⟩ (per unit γ̇)
  double omega_z_body = 0.0;  // ⟨ω_z⟩ including the spin about the axis
};

// Ensemble statistics: time-averaged (steady()) or at one strain (transient()).
struct JefferyStatistics {
  double strain = 0.0;  // transient: the strain γ; steady(): the averaging period T
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Identity() / 3.0;  // ⟨uu⟩
  stats::NematicOrder order;          // from Q = ⟨uu⟩ − I/3
  double S4 = 0.0;             // ⟨P4(u·n)⟩ about order.director
  double omega_tilde = 0.0;       // −2⟨(u × u̇)_z⟩
  double omega_tilde_body = 0.0;  // −2⟨ω_z⟩, spin included
};

// The single particle tumbling in the flow–gradient plane (analytic).
struct JefferyInPlane {
  double period = 0.0;       // 2π(α + 1/α)
  double omega_tilde = 0.0;  // 2α/(α²+1)
  double order_2d = 0.0;     // ⟨cos 2ϑ⟩ = (α − 1)/(α + 1)
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // diag(α, 1, 0)/(α + 1)
  stats::NematicOrder order;        // S2 = (2α − 1)/(2(α + 1)), η = 0, r = 1/(α + 1)
  double S4 = 0.0;           // ⟨P4(u_x)⟩ = (16α² − 13α + 6)/(16(α + 1)²)
};

class JefferyReference {
 public:
  // alpha >= 1; quadNodes: nodes per direction of the u0 quadrature (0 = automatic).
  explicit JefferyReference(double alpha, int quadNodes = 0);
  explicit JefferyReference(const JefferyConfig& config);

  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  int quadNodes() const { return nodes_; }
  double period() const;          // T = 2π(α + 1/α), in strain
  double orbitFrequency() const;  // ω0 = α/(α²+1); the phase ψ decreases at this rate

  Eigen::Matrix3d velocityGradient() const;  // M = Ω + βE
  // Jeffery's equation u̇ = M u − (u·M u) u (u need not be normalised exactly).
  Eigen::Vector3d velocity(const Eigen::Vector3d& u) const;
  // Exact orbit map: u(γ) from u(0) = u0 (normalised here).
  Eigen::Vector3d evolve(const Eigen::Vector3d& u0, double strain) const;
  // In-plane axis rotation rate ω_z/γ̇ = −½(1 − β cos 2ϑ), ϑ in radians.
  static double inPlaneRate(double alpha, double vartheta);
  // Jeffery's orbit constant C = √(x0²/α² + y0²)/|z0| (+∞ in the flow–gradient plane).
  double orbitConstant(const Eigen::Vector3d& u0) const;
  // The orbit phase ψ0 = atan2(y0, x0/α) (ψ(γ) = ψ0 − ω0 γ).
  double orbitPhase(const Eigen::Vector3d& u0) const;

  // Closed-form averages over one period of the orbit through u0.
  JefferyOrbitMoments orbitAverage(const Eigen::Vector3d& u0) const;
  // Long-strain average of the ensemble started isotropic.
  JefferyStatistics steady() const;
  // The ensemble started isotropic, at strain γ >= 0.
  JefferyStatistics transient(double strain) const;
  std::vector<JefferyStatistics> transient(const std::vector<double>& strains) const;
  // The single in-plane tumbling particle.
  JefferyInPlane inPlane() const;
  // Time-averaged pdf of ϑ ∈ [−π/2, π/2) for the in-plane particle:
  // √(1 − β²)/(π (1 − β cos 2ϑ)) (per radian).
  double inPlaneAnglePdf(double vartheta) const;

  // Long-strain average density f_avg(u) per solid angle (∫_{S²} f_avg dΩ = 1).
  double timeAveragedDensity(const Eigen::Vector3d& u) const;
  // f̄(θ): f_avg averaged over the azimuth about the flow axis x (the director of the
  // time-averaged Q for α > 1), θ ∈ [0, π/2] in radians.
  double polarDensity(double theta) const;
  // f̃ on `bins` uniform bins of [0, π/2] (bin averages, normalised).
  PolarDistribution polarDistribution(int bins = 90) const;

 private:
  double omegaTildeFromMoments(const Eigen::Matrix3d& uu) const;
  double alpha_;
  double beta_;
  int nodes_;
};

}  // namespace granlc::solver

#include "dem/integrate/NoSquishRotation.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

namespace {

std::string vecText(const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); }

void checkStep(double h) {
  if (!std::isfinite(h)) throw ParameterError("dt", "finite", fmt::format("{:g}", h));
}

// Taylor polynomials in x² of sin(x)/x (to x⁸) and cos x (to x¹⁰), nested (Horner) form.
inline double sincPoly(double x2) {
  return 1.0 - x2 * (1.0 / 6.0) *
                   (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0))));
}
inline double cosPoly(double x2) {
  return 1.0 - x2 * 0.5 *
                   (1.0 - x2 * (1.0 / 12.0) *
                              (1.0 - x2 * (1.0 / 30.0) *
                                         (1.0 - x2 * (1.0 / 56.0) * (1.0 - x2 * (1.0 / 90.0)))));
}

// sin x and cos x; below |x| = 0.1 (every half-angle of a DEM step) by their Taylor
// polynomials, whose truncation error there (< 3e-18 relative) is below the double
// rounding, so the result matches std::sin / std::cos to round-off without the libm call.
inline void sinCos(double x, double& s, double& c) {
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    s = x * sincPoly(x2);
    c = cosPoly(x2);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

// sin(x)/x (1 at x = 0) and cos x.
inline void sincCos(double x, double& sc, double& c) {
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    sc = sincPoly(x2);
    c = cosPoly(x2);
  } else {
    sc = std::sin(x) / x;
    c = std::cos(x);
  }
}

// Runs f(i) for i in [begin, end): OpenMP (static schedule) from kParallelThreshold grains
// up, a plain loop below (no OpenMP call at all). Every grain is updated independently, so
// the result does not depend on the thread count.
constexpr std::int64_t kParallelThreshold = 256;  // ≈ 0.2 µs per grain: worth a fork from a few hundred

template <class F>
void forEach(std::size_t begin, std::size_t end, const F& f) {
  const auto b = static_cast<std::int64_t>(begin), e = static_cast<std::int64_t>(end);
  if (e - b < kParallelThreshold) {
    for (std::size_t i = begin; i < end; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t s = b; s < e; ++s) f(static_cast<std::size_t>(s));
}

}  // namespace

void NoSquishRotation::validate(const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& I = p.inertia[i];
    const bool positive = std::isfinite(I.x()) && std::isfinite(I.y()) && std::isfinite(I.z()) &&
                          I.x() > 0.0 && I.y() > 0.0 && I.z() > 0.0;
    if (!positive)
      throw ParameterError(fmt::format("inertia (grain {})", p.id.empty() ? i : p.id[i]),
                           "finite principal moments > 0", vecText(I));
    // Principal moments of any rigid body obey I_i ≤ I_j + I_k; allow round-off.
    const double slack = 1e-12 * I.sum();
    if (I.x() > I.y() + I.z() + slack || I.y() > I.z() + I.x() + slack ||
        I.z() > I.x() + I.y() + slack)
      throw ParameterError(fmt::format("inertia (grain {})", p.id.empty() ? i : p.id[i]),
                           "principal moments obeying I_i <= I_j + I_k", vecText(I));
    const double n = p.q[i].norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
      throw ParameterError(fmt::format("orientation (grain {})", p.id.empty() ? i : p.id[i]),
                           "a unit quaternion (|q| = 1 within 1e-6)", fmt::format("|q| = {:.9g}", n));
  }
}

Vec3 NoSquishRotation::bodyMomentum(const Quat& q, const Vec3& inertia, const Vec3& omegaLab) {
  return inertia.cwiseProduct(q.conjugate() * omegaLab);
}

Vec3 NoSquishRotation::labOmega(const Quat& q, const Vec3& inertia, const Vec3& piBody) {
  return q * piBody.cwiseQuotient(inertia);
}

Vec3 NoSquishRotation::labAngularMomentum(const Quat& q, const Vec3& inertia,
                                          const Vec3& omegaLab) {
  return q * bodyMomentum(q, inertia, omegaLab);
}

double NoSquishRotation::kineticEnergy(const Quat& q, const Vec3& inertia, const Vec3& omegaLab) {
  const Vec3 w = q.conjugate() * omegaLab;
  return 0.5 * w.dot(inertia.cwiseProduct(w));
}

void NoSquishRotation::rotateAboutBodyAxis(Quat& q, Vec3& piBody, int axis, double rate,
                                           double h) {
  const int k = axis, i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double half = 0.5 * rate * piBody[k] * h;  // θ/2
  double sh, ch;
  sinCos(half, sh, ch);
  // q ← q ⊗ (cos θ/2, sin θ/2 e_k); Eigen stores coeffs() = (x, y, z, w).
  Eigen::Vector4d c = q.coeffs();
  const double w = c[3], vk = c[k], vi = c[i], vj = c[j];
  c[3] = ch * w - sh * vk;
  c[k] = ch * vk + sh * w;
  c[i] = ch * vi + sh * vj;
  c[j] = ch * vj - sh * vi;
  q.coeffs() = c;
  // π ← Rot(e_k, −θ) π.
  const double cs = 1.0 - 2.0 * sh * sh, sn = 2.0 * sh * ch;
  const double pi_i = piBody[i], pi_j = piBody[j];
  piBody[i] = cs * pi_i + sn * pi_j;
  piBody[j] = -sn * pi_i + cs * pi_j;
}

void NoSquishRotation::rotateSpherical(Quat& q, const Vec3& piBody, double inverseInertia,
                                       double h) {
  // θ/2 = |π| h / (2 I_r); the rotation quaternion is (cos θ/2, sin(θ/2)/|π| · π).
  const double k = 0.5 * inverseInertia * h;
  const double half = k * piBody.norm();
  double sc, c;
  sincCos(half, sc, c);
  const double s = k * sc;
  q = q * Quat(c, s * piBody.x(), s * piBody.y(), s * piBody.z());
}

void NoSquishRotation::freeRotation(Quat& q, Vec3& piBody, const Vec3& inertia, double h,
                                    Splitting splitting) {
  const Vec3 inv = inertia.cwiseInverse();
  if (splitting == Splitting::Classic) {
    rotateAboutBodyAxis(q, piBody, 2, inv.z(), 0.5 * h);
    rotateAboutBodyAxis(q, piBody, 1, inv.y(), 0.5 * h);
    rotateAboutBodyAxis(q, piBody, 0, inv.x(), h);
    rotateAboutBodyAxis(q, piBody, 1, inv.y(), 0.5 * h);
    rotateAboutBodyAxis(q, piBody, 2, inv.z(), 0.5 * h);
    return;
  }
  // Spherical splitting: reference axis r minimising |d_a d_b|, d_k = 1/I_k − 1/I_r.
  int r = 0;
  double best = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double score =
        std::abs((inv[(c + 1) % 3] - inv[c]) * (inv[(c + 2) % 3] - inv[c]));
    if (c == 0 || score < best) {
      best = score;
      r = c;
    }
  }
  // The two remaining axes; the higher index is the outer (half-step) one.
  int inner = (r + 1) % 3, outer = (r + 2) % 3;
  if (inner > outer) std::swap(inner, outer);
  const double dIn = inv[inner] - inv[r], dOut = inv[outer] - inv[r];
  if (dIn == 0.0) {
    if (dOut != 0.0) rotateAboutBodyAxis(q, piBody, outer, dOut, h);
  } else if (dOut == 0.0) {
    rotateAboutBodyAxis(q, piBody, inner, dIn, h);
  } else {
    rotateAboutBodyAxis(q, piBody, outer, dOut, 0.5 * h);
    rotateAboutBodyAxis(q, piBody, inner, dIn, h);
    rotateAboutBodyAxis(q, piBody, outer, dOut, 0.5 * h);
  }
  // |π|² commutes with every other flow, so its place in the sequence does not matter.
  rotateSpherical(q, piBody, inv[r], h);
}

void NoSquishRotation::halfKick(Particles& p, double h) const { halfKick(p, h, 0, p.size()); }

void NoSquishRotation::halfKick(Particles& p, double h, std::size_t begin,
                                std::size_t end) const {
  checkStep(h);
  const double half = 0.5 * h;
  // ΔL = (h/2) τ  ⇔  Δω = (h/2) R I⁻¹ Rᵀ τ.
  auto kick = [&p, half](std::size_t i) {
    const Quat& q = p.q[i];
    p.omega[i] += half * (q * (q.conjugate() * p.torque[i]).cwiseQuotient(p.inertia[i]));
  };
  forEach(begin, end, kick);
}

void NoSquishRotation::drift(Particles& p, double h) const { drift(p, h, 0, p.size()); }

void NoSquishRotation::drift(Particles& p, double h, std::size_t begin, std::size_t end) const {
  checkStep(h);
  const Splitting splitting = splitting_;
  auto rotate = [&p, h, splitting](std::size_t i) {
    Quat& q = p.q[i];
    const Vec3& I = p.inertia[i];
    Vec3 pi = bodyMomentum(q, I, p.omega[i]);
    freeRotation(q, pi, I, h, splitting);
    // The splitting keeps |q| = 1 up to round-off (~1e-17 per step, tests/dem/test_rotation);
    // the ω ↔ π conversions need an orthogonal R, so that drift is removed here (otherwise
    // it feeds a systematic O(n ε) error into L and T).
    q.normalize();
    p.omega[i] = labOmega(q, I, pi);
  };
  forEach(begin, end, rotate);
}

}  // namespace granlc::dem

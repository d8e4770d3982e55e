#include "dem/shape/Superellipsoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/Error.hpp"

namespace granlc::dem {

namespace {

std::string num(double v) { return std::to_string(v); }

// t^n for a small non-negative integer n, by multiplication.
inline double powInt(double t, int n) {
  double r = 1.0;
  for (int k = 0; k < n; ++k) r *= t;
  return r;
}

double betaFn(double x, double y) {
  return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
}

// ∫ |x|^α |y|^β over the unit superellipse |x|^p + |y|^p ≤ 1 (Dirichlet's integral).
double superellipseMoment(double p, double alpha, double beta) {
  return 4.0 / (p * p) * std::tgamma((alpha + 1.0) / p) * std::tgamma((beta + 1.0) / p) /
         std::tgamma((alpha + beta + 2.0) / p + 1.0);
}

// Maximise f on [0, π/2] by dense sampling and a golden-section refinement of the best
// bracket (the functions used here are smooth and unimodal on the bracket).
template <class Fn>
double maximiseOnQuarter(Fn f) {
  const int n = 256;
  const double h = 0.5 * M_PI / n;
  int best = 0;
  double fbest = f(0.0);
  for (int k = 1; k <= n; ++k) {
    const double v = f(k * h);
    if (v > fbest) {
      fbest = v;
      best = k;
    }
  }
  double lo = std::max(0.0, (best - 1) * h), hi = std::min(0.5 * M_PI, (best + 1) * h);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 80; ++it) {
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    }
  }
  return std::max({fbest, f1, f2});
}

}  // namespace

Superellipsoid::Superellipsoid(double a, double c, double n1, double n2)
    : a_(a), c_(c), n1_(n1), n2_(n2) {
  if (!(std::isfinite(a) && a > 0.0)) throw ParameterError("semi-axis a", "> 0 and finite", num(a));
  if (!(std::isfinite(c) && c > 0.0)) throw ParameterError("semi-axis c", "> 0 and finite", num(c));
  if (!(std::isfinite(n1) && n1 >= 2.0 && n1 <= 100.0))
    throw ParameterError("shape exponent n1", "in [2, 100]", num(n1));
  if (!(std::isfinite(n2) && n2 >= 2.0 && n2 <= 100.0))
    throw ParameterError("shape exponent n2", "in [2, 100]", num(n2));
  quadratic_ = (n1 == 2.0 && n2 == 2.0);
  n2Two_ = (n2 == 2.0);
  n1Integer_ = (n1 == std::floor(n1));
  halfIntegerRatio_ = n2Two_ && n1Integer_;
  invA2_ = 1.0 / (a * a);
  invC2_ = 1.0 / (c * c);
  computeProperties();
}

Superellipsoid Superellipsoid::withVolumeEquivalentDiameter(double diameter) const {
  if (!(std::isfinite(diameter) && diameter > 0.0))
    throw ParameterError("volume-equivalent diameter", "> 0 and finite", num(diameter));
  const double s = 0.5 * diameter / rEq_;
  return {a_ * s, c_ * s, n1_, n2_};
}

void Superellipsoid::computeProperties() {
  const double p = n2_, q = n1_;
  const double area0 = superellipseMoment(p, 0.0, 0.0);  // unit superellipse area
  const double mx2 = superellipseMoment(p, 2.0, 0.0);    // ∫ x² over it
  // ∫_{-c}^{c} s(z)^k dz = (2c/q) B(1/q, k/q + 1), s(z) = (1 − |z/c|^q)^{1/q}
  const double a2 = a_ * a_;
  volume_ = a2 * area0 * (2.0 * c_ / q) * betaFn(1.0 / q, 2.0 / q + 1.0);
  const double ix2 = a2 * a2 * mx2 * (2.0 * c_ / q) * betaFn(1.0 / q, 4.0 / q + 1.0);
  const double iz2 = a2 * area0 * (2.0 * c_ * c_ * c_ / q) * betaFn(3.0 / q, 2.0 / q + 1.0);
  momentsPerDensity_ = Vec3(ix2 + iz2, ix2 + iz2, 2.0 * ix2);
  rEq_ = std::cbrt(3.0 * volume_ / (4.0 * M_PI));

  // Profile: s^q + t^q = 1, s = cos^{2/q} θ (radial, scaled by the cross-section's largest
  // in-plane radius a·2^{1/2 − 1/p}), t = sin^{2/q} θ (axial, scaled by c).
  rAxial_ = a_ * std::pow(2.0, 0.5 - 1.0 / p);
  if (quadratic_) {  // spheroid: closed forms (capsule of radius a about [−(c − a), c − a])
    rBound_ = std::max(a_, c_) * (1.0 + 1e-12);
    capsuleH_ = std::max(0.0, c_ - a_) * (1.0 + 1e-12);
    return;
  }
  const double rA = rAxial_, cc = c_;
  auto s = [q](double th) { return std::pow(std::max(0.0, std::cos(th)), 2.0 / q); };
  auto t = [q](double th) { return std::pow(std::max(0.0, std::sin(th)), 2.0 / q); };
  rBound_ = std::sqrt(maximiseOnQuarter([&](double th) {
    const double r = rA * s(th), z = cc * t(th);
    return r * r + z * z;
  }));
  // Capsule of radius rA about [−h, h]: a point (r, z) is inside iff |z| − √(rA² − r²) ≤ h.
  const double h = maximiseOnQuarter([&](double th) {
    const double r = rA * s(th), z = cc * t(th);
    return z - std::sqrt(std::max(0.0, rA * rA - r * r));
  });
  capsuleH_ = std::max(0.0, h) + 1e-9 * std::max(a_, c_);
  rBound_ *= 1.0 + 1e-12;
}

// ---------------------------------------------------------------------------------------

double Superellipsoid::radialPart(double x, double y, double* gx, double* gy, double* hxx,
                                  double* hxy, double* hyy) const {
  const double e = 0.5 * n1_ / (0.5 * n2_);  // exponent of u = (|x|^p + |y|^p)/a^p: n1/n2
  if (n2Two_) {
    const double u = (x * x + y * y) * invA2_;
    if (u <= 0.0) {
      if (gx) {
        *gx = *gy = 0.0;
        const double h0 = (n1_ == 2.0) ? 2.0 * invA2_ : 0.0;
        if (hxx) {
          *hxx = *hyy = h0;
          *hxy = 0.0;
        }
      }
      return 0.0;
    }
    double w;
    if (n1_ == 2.0) {
      w = u;
    } else if (halfIntegerRatio_) {
      const int n = static_cast<int>(n1_);
      w = powInt(u, n / 2);
      if (n % 2) w *= std::sqrt(u);
    } else {
      w = std::pow(u, e);
    }
    if (gx) {
      const double d1 = e * w / u;  // dw/du
      const double ux = 2.0 * x * invA2_, uy = 2.0 * y * invA2_;
      *gx = d1 * ux;
      *gy = d1 * uy;
      if (hxx) {
        const double d2 = (e - 1.0) * d1 / u;  // d²w/du²
        const double uxx = 2.0 * invA2_;
        *hxx = d2 * ux * ux + d1 * uxx;
        *hyy = d2 * uy * uy + d1 * uxx;
        *hxy = d2 * ux * uy;
      }
    }
    return w;
  }
  // general cross-section exponent p = n2
  const double p = n2_;
  const double ap = std::pow(a_, p);
  const double ax = std::abs(x), ay = std::abs(y);
  const double pxm2 = ax > 0.0 ? std::pow(ax, p - 2.0) : 0.0;
  const double pym2 = ay > 0.0 ? std::pow(ay, p - 2.0) : 0.0;
  const double u = (pxm2 * ax * ax + pym2 * ay * ay) / ap;
  if (u <= 0.0) {
    if (gx) {
      *gx = *gy = 0.0;
      if (hxx) *hxx = *hyy = *hxy = 0.0;
    }
    return 0.0;
  }
  const double w = std::pow(u, e);
  if (gx) {
    const double d1 = e * w / u;
    const double ux = p * pxm2 * x / ap, uy = p * pym2 * y / ap;
    *gx = d1 * ux;
    *gy = d1 * uy;
    if (hxx) {
      const double d2 = (e - 1.0) * d1 / u;
      *hxx = d2 * ux * ux + d1 * p * (p - 1.0) * pxm2 / ap;
      *hyy = d2 * uy * uy + d1 * p * (p - 1.0) * pym2 / ap;
      *hxy = d2 * ux * uy;
    }
  }
  return w;
}

double Superellipsoid::axialPart(double z, double* gz, double* hzz) const {
  if (n1_ == 2.0) {
    if (gz) *gz = 2.0 * z * invC2_;
    if (hzz) *hzz = 2.0 * invC2_;
    return z * z * invC2_;
  }
  const double t = std::abs(z) / c_;
  double tm2;  // t^{n1 − 2}
  if (n1Integer_) {
    tm2 = powInt(t, static_cast<int>(n1_) - 2);
  } else {
    tm2 = t > 0.0 ? std::pow(t, n1_ - 2.0) : 0.0;
  }
  if (gz) *gz = n1_ * tm2 * t * (z < 0.0 ? -1.0 : 1.0) / c_;
  if (hzz) *hzz = n1_ * (n1_ - 1.0) * tm2 * invC2_;
  return tm2 * t * t;
}

double Superellipsoid::value(const Vec3& X) const {
  if (quadratic_) return (X.x() * X.x() + X.y() * X.y()) * invA2_ + X.z() * X.z() * invC2_ - 1.0;
  return radialPart(X.x(), X.y(), nullptr, nullptr, nullptr, nullptr, nullptr) +
         axialPart(X.z(), nullptr, nullptr) - 1.0;
}

double Superellipsoid::valueGradient(const Vec3& X, Vec3& grad) const {
  if (quadratic_) {
    grad = Vec3(2.0 * X.x() * invA2_, 2.0 * X.y() * invA2_, 2.0 * X.z() * invC2_);
    return (X.x() * X.x() + X.y() * X.y()) * invA2_ + X.z() * X.z() * invC2_ - 1.0;
  }
  double gx, gy, gz;
  const double w = radialPart(X.x(), X.y(), &gx, &gy, nullptr, nullptr, nullptr);
  const double v = axialPart(X.z(), &gz, nullptr);
  grad = Vec3(gx, gy, gz);
  return w + v - 1.0;
}

double Superellipsoid::valueGradientHessian(const Vec3& X, Vec3& grad, Mat3& hess) const {
  if (quadratic_) {
    grad = Vec3(2.0 * X.x() * invA2_, 2.0 * X.y() * invA2_, 2.0 * X.z() * invC2_);
    hess.setZero();
    hess(0, 0) = hess(1, 1) = 2.0 * invA2_;
    hess(2, 2) = 2.0 * invC2_;
    return (X.x() * X.x() + X.y() * X.y()) * invA2_ + X.z() * X.z() * invC2_ - 1.0;
  }
  double gx, gy, gz, hxx, hxy, hyy, hzz;
  const double w = radialPart(X.x(), X.y(), &gx, &gy, &hxx, &hxy, &hyy);
  const double v = axialPart(X.z(), &gz, &hzz);
  grad = Vec3(gx, gy, gz);
  hess << hxx, hxy, 0.0, hxy, hyy, 0.0, 0.0, 0.0, hzz;
  return w + v - 1.0;
}

double Superellipsoid::radialExtent(const Vec3& e) const {
  if (quadratic_) return 1.0 / std::sqrt(value(e) + 1.0);
  return std::pow(value(e) + 1.0, -1.0 / n1_);
}

bool Superellipsoid::rayExit(const Vec3& origin, const Vec3& dir, double& s) const {
  const double sc = -origin.dot(dir);
  s = sc + rBound_ * 1.001;  // beyond the shape: F > 0 and increasing along the line
  Vec3 g;
  for (int it = 0; it < 200; ++it) {
    const double f = valueGradient(origin + s * dir, g);
    const double fp = g.dot(dir);
    if (!(fp > 0.0) || s < sc - rBound_) return false;  // passed the minimum: line misses
    const double ds = f / fp;
    s -= ds;
    if (std::abs(ds) <= 1e-15 * rBound_) return value(origin + s * dir) <= 1e-12;
  }
  return false;
}

Vec3 Superellipsoid::supportPointGeneral(const Vec3& n) const {
  // The shape is the unit ball of the norm N(X) = ‖(‖(x, y)‖_p / a, z/c)‖_q, so the support
  // point is ∇N*(n) with the dual norm N*(n) = ‖(a ‖(n_x, n_y)‖_{p'}, c n_z)‖_{q'}.
  const double p = n2_, q = n1_, pd = p / (p - 1.0), qd = q / (q - 1.0);
  const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  const double r = std::pow(std::pow(ax, pd) + std::pow(ay, pd), 1.0 / pd);
  const double A = a_ * r, C = c_ * az;
  const double Ns = std::pow(std::pow(A, qd) + std::pow(C, qd), 1.0 / qd);
  const double zc = c_ * std::pow(C / Ns, qd - 1.0);
  Vec3 X(0.0, 0.0, n.z() < 0.0 ? -zc : zc);
  if (r > 0.0) {
    const double radial = a_ * std::pow(A / Ns, qd - 1.0);
    X.x() = radial * std::pow(ax / r, pd - 1.0) * (n.x() < 0.0 ? -1.0 : 1.0);
    X.y() = radial * std::pow(ay / r, pd - 1.0) * (n.y() < 0.0 ? -1.0 : 1.0);
  }
  return X;
}

Mat3 Superellipsoid::supportHessianGeneral(const Vec3& n) const {
  if (!n2Two_) {  // central differences of the support point (0-homogeneous in n)
    const double step = 1e-6;
    Mat3 W;
    for (int j = 0; j < 3; ++j) {
      Vec3 e = Vec3::Zero();
      e[j] = step;
      W.col(j) = (supportPoint(n + e) - supportPoint(n - e)) / (2.0 * step);
    }
    return 0.5 * (W + W.transpose());
  }
  // n2 = 2: h(n) = N(U, V) = (U^q + V^q)^{1/q} with U = a ρ, V = c|n_z|, ρ = |(n_x, n_y)|,
  // q = n1/(n1 − 1); U and V floored at 1e-9 N where the radius of curvature is infinite.
  const double q = n1_ / (n1_ - 1.0);
  const double rho = std::sqrt(n.x() * n.x() + n.y() * n.y());  // |n| = 1: no overflow
  const double U0 = a_ * rho, V0 = c_ * std::abs(n.z());
  const double N = std::pow(std::pow(U0, q) + std::pow(V0, q), 1.0 / q);
  const double U = std::max(U0, 1e-9 * N), V = std::max(V0, 1e-9 * N);
  const double k = (q - 1.0) * std::pow(N, 1.0 - 2.0 * q);
  const double NUU = k * std::pow(U, q - 2.0) * std::pow(V, q);
  const double NVV = k * std::pow(V, q - 2.0) * std::pow(U, q);
  const double NUV = -k * std::pow(U, q - 1.0) * std::pow(V, q - 1.0);
  const double gRhoOverRho = a_ * a_ * std::pow(U, q - 2.0) * std::pow(N, 1.0 - q);
  const double sz = n.z() < 0.0 ? -1.0 : 1.0;
  const Vec3 e = rho > 0.0 ? Vec3(n.x() / rho, n.y() / rho, 0.0) : Vec3(Vec3::UnitX());
  const Vec3 z = Vec3::UnitZ();
  Mat3 W = (a_ * a_ * NUU - gRhoOverRho) * (e * e.transpose()) +
           (a_ * c_ * NUV * sz) * (e * z.transpose() + z * e.transpose()) +
           (c_ * c_ * NVV) * (z * z.transpose());
  W(0, 0) += gRhoOverRho;
  W(1, 1) += gRhoOverRho;
  return W;
}

Superellipsoid::Curvatures Superellipsoid::curvatures(const Vec3& X) const {
  Vec3 g;
  Mat3 H;
  valueGradientHessian(X, g, H);
  // adjugate of the symmetric Hessian
  Mat3 adj;
  adj(0, 0) = H(1, 1) * H(2, 2) - H(1, 2) * H(2, 1);
  adj(0, 1) = H(0, 2) * H(2, 1) - H(0, 1) * H(2, 2);
  adj(0, 2) = H(0, 1) * H(1, 2) - H(0, 2) * H(1, 1);
  adj(1, 0) = H(1, 2) * H(2, 0) - H(1, 0) * H(2, 2);
  adj(1, 1) = H(0, 0) * H(2, 2) - H(0, 2) * H(2, 0);
  adj(1, 2) = H(0, 2) * H(1, 0) - H(0, 0) * H(1, 2);
  adj(2, 0) = H(1, 0) * H(2, 1) - H(1, 1) * H(2, 0);
  adj(2, 1) = H(0, 1) * H(2, 0) - H(0, 0) * H(2, 1);
  adj(2, 2) = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
  const double g2 = g.squaredNorm(), gn = std::sqrt(g2);
  Curvatures k;
  k.gaussian = g.dot(adj * g) / (g2 * g2);
  k.mean = (g2 * H.trace() - g.dot(H * g)) / (2.0 * g2 * gn);
  const double disc = std::sqrt(std::max(0.0, k.mean * k.mean - k.gaussian));
  k.k1 = k.mean + disc;
  k.k2 = k.mean - disc;
  return k;
}

}  // namespace granlc::dem

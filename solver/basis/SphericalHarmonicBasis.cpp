#include "solver/basis/SphericalHarmonicBasis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/Error.hpp"
#include "solver/basis/AssociatedLegendre.hpp"

namespace granlc::solver {

SphericalHarmonicBasis::SphericalHarmonicBasis(int lmax, Symmetry symmetry)
    : lmax_(lmax), symmetry_(symmetry), size_(0) {
  if (lmax < 0 || lmax % 2 != 0) {
    throw ParameterError("L", "an even integer >= 0", std::to_string(lmax));
  }
  for (int l = 0; l <= lmax; l += 2) {
    for (int m = -l; m <= l; m += mStep()) {
      l_.push_back(l);
      m_.push_back(m);
    }
  }
  size_ = l_.size();
}

bool SphericalHarmonicBasis::contains(int l, int m) const {
  if (l < 0 || l > lmax_ || l % 2 != 0 || m < -l || m > l) return false;
  return symmetry_ == Symmetry::Full || (m % 2 == 0);
}

std::size_t SphericalHarmonicBasis::offset(int l) const {
  const std::size_t k = static_cast<std::size_t>(l / 2);  // number of even degrees below l
  // Full: Σ_{j<k} (4j+1) = k(2k−1);  Reflection: Σ_{j<k} (2j+1) = k².
  return symmetry_ == Symmetry::Full ? k * (2 * k - 1) : k * k;
}

std::size_t SphericalHarmonicBasis::index(int l, int m) const {
  const std::size_t shift = static_cast<std::size_t>(m + l);
  return offset(l) + (symmetry_ == Symmetry::Full ? shift : shift / 2);
}

void SphericalHarmonicBasis::evaluate(const std::array<double, 3>& u, double* out) const {
  const double x = std::clamp(u[2], -1.0, 1.0);
  const double phi = std::atan2(u[1], u[0]);
  std::vector<double> p(static_cast<std::size_t>(lmax_) + 1);
  for (int m = 0; m <= lmax_; m += mStep()) {
    associatedLegendre(m, lmax_, x, p.data());
    const double c = m == 0 ? 1.0 : std::numbers::sqrt2 * std::cos(m * phi);
    const double s = std::numbers::sqrt2 * std::sin(m * phi);
    for (int l = (m % 2 == 0 ? m : m + 1); l <= lmax_; l += 2) {
      const double v = p[static_cast<std::size_t>(l - m)];
      out[index(l, m)] = v * c;
      if (m > 0) out[index(l, -m)] = v * s;
    }
  }
}

std::vector<double> SphericalHarmonicBasis::evaluate(const std::array<double, 3>& u) const {
  std::vector<double> out(size_);
  evaluate(u, out.data());
  return out;
}

std::vector<double> SphericalHarmonicBasis::convert(const SphericalHarmonicBasis& from,
                                                    const double* coeffs,
                                                    const SphericalHarmonicBasis& to) {
  std::vector<double> out(to.size(), 0.0);
  for (std::size_t i = 0; i < from.size(); ++i) {
    const int l = from.l_[i], m = from.m_[i];
    if (to.contains(l, m)) out[to.index(l, m)] = coeffs[i];
  }
  return out;
}

}  // namespace granlc::solver

#include "dem/setup/GrainGenerator.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

GrainGenerator::GrainGenerator(std::size_t count, double polydispersity, double density)
    : count_(count), delta_(polydispersity), density_(density) {
  if (count < 2) throw ParameterError("grains", ">= 2", std::to_string(count));
  if (!(polydispersity >= 0.0 && polydispersity < 1.0))
    throw ParameterError("polydispersity", "in [0, 1)", fmt::format("{}", polydispersity));
  if (!(density > 0.0)) throw ParameterError("density", "> 0", fmt::format("{}", density));
}

void GrainGenerator::setSphere(Particles& p, std::size_t i, double radius, double density) {
  p.radius[i] = radius;
  p.semiAxes[i] = Vec3::Constant(radius);
  p.mass[i] = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  p.inertia[i] = Vec3::Constant(0.4 * p.mass[i] * radius * radius);
}

GrainGenerator& GrainGenerator::withShape(double alpha, double n1, double n2) {
  if (!(alpha >= 1.0 && alpha <= 10.0)) throw ParameterError("alpha", "in [1, 10]", fmt::format("{}", alpha));
  (void)Superellipsoid(1.0, alpha, n1, n2);  // validates n1, n2
  shaped_ = true;
  alpha_ = alpha;
  n1_ = n1;
  n2_ = n2;
  return *this;
}

Particles GrainGenerator::generate(std::mt19937_64& rng) const {
  Particles p;
  p.resize(count_);
  std::uniform_real_distribution<double> size(1.0 - delta_, 1.0 + delta_);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> d(count_);
  double sum = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    d[i] = delta_ > 0.0 ? size(rng) : 1.0;
    sum += d[i];
  }
  const double scale = static_cast<double>(count_) / sum;  // number-mean diameter → 1
  for (std::size_t i = 0; i < count_; ++i) {
    p.id[i] = i + 1;
    if (shaped_) {
      const Superellipsoid s = Superellipsoid(1.0, alpha_, n1_, n2_).withVolumeEquivalentDiameter(d[i] * scale);
      p.semiAxes[i] = Vec3(s.a(), s.a(), s.c());
      p.mass[i] = s.mass(density_);
      p.inertia[i] = s.principalMoments(density_);
      p.radius[i] = s.boundingRadius();
    } else {
      setSphere(p, i, 0.5 * d[i] * scale, density_);
    }
    Quat q;
    do {
      q = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    } while (q.norm() < 1e-6);
    p.q[i] = q.normalized();
  }
  if (shaped_) p.setShapes(n1_, n2_);
  return p;
}

double GrainGenerator::solidVolume(const Particles& p) {
  double v = 0.0;
  if (p.shaped()) {
    for (const Superellipsoid& s : p.shape) v += s.volume();
    return v;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    v += 4.0 / 3.0 * std::numbers::pi * p.semiAxes[i].x() * p.semiAxes[i].y() * p.semiAxes[i].z();
  return v;
}

}  // namespace granlc::dem

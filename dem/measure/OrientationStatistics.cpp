#include "dem/measure/OrientationStatistics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/Error.hpp"
#include "stats/BlockAverage.hpp"

namespace granlc::dem {
namespace {

constexpr double kPi = std::numbers::pi;

// Unit vector of grain i in frame k, in double precision.
Eigen::Vector3d unit(const SnapshotSeries& s, std::size_t k, std::size_t i) {
  const float* p = s.u(k, i);
  const Eigen::Vector3d v(p[0], p[1], p[2]);
  const double n = v.norm();
  if (!std::isfinite(n) || n == 0.0)
    throw InputError("orientation statistics: orientation of grain " + std::to_string(i) + " in frame " +
                     std::to_string(k) + " is zero or not finite");
  return v / n;
}

// Σ u uᵀ of one frame (not normalised).
Eigen::Matrix3d frameMoment(const SnapshotSeries& s, std::size_t k) {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (std::size_t i = 0; i < s.grains; ++i) {
    const Eigen::Vector3d u = unit(s, k, i);
    xx += u.x() * u.x();
    xy += u.x() * u.y();
    xz += u.x() * u.z();
    yy += u.y() * u.y();
    yz += u.y() * u.z();
    zz += u.z() * u.z();
  }
  Eigen::Matrix3d m;
  m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m;
}

double frameS4(const SnapshotSeries& s, std::size_t k, const Eigen::Vector3d& n) {
  double acc = 0.0;
  for (std::size_t i = 0; i < s.grains; ++i) acc += stats::legendreP4(unit(s, k, i).dot(n));
  return acc / static_cast<double>(s.grains);
}

}  // namespace

OrientationStatisticsResult OrientationStatistics::compute(const SnapshotSeries& s, std::size_t first,
                                                           std::size_t last, int thetaBins) {
  if (thetaBins < 1) throw ParameterError("theta-bins", ">= 1", std::to_string(thetaBins));
  if (s.grains == 0) throw InputError("orientation statistics: the snapshots have no grains");
  if (s.orientation.size() != s.frames() * s.grains * 3)
    throw InputError("orientation statistics: orientation array has " + std::to_string(s.orientation.size()) +
                     " values for " + std::to_string(s.frames()) + " frames of " + std::to_string(s.grains) +
                     " grains");
  if (first >= last || last > s.frames())
    throw InputError("orientation statistics: empty or invalid frame range [" + std::to_string(first) + ", " +
                     std::to_string(last) + ") of " + std::to_string(s.frames()) + " frames");

  OrientationStatisticsResult res;
  const std::size_t frames = last - first;
  const double invN = 1.0 / static_cast<double>(s.grains);
  Eigen::Matrix3d pooled = Eigen::Matrix3d::Zero();
  std::vector<stats::NematicOrder> perFrame(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const Eigen::Matrix3d m = frameMoment(s, first + f);
    pooled += m;
    Eigen::Matrix3d mm = m * invN;
    mm /= mm.trace();  // exact unit trace against rounding
    perFrame[f] = stats::nematicOrder(mm);
  }
  pooled /= pooled.trace();
  res.order = stats::nematicOrder(pooled);
  const Eigen::Vector3d n = res.order.director;

  res.strain.resize(frames);
  res.S2.resize(frames);
  res.S4series.resize(frames);
  res.eta_deg.resize(frames);
  res.r.resize(frames);
  double s4 = 0.0;
  for (std::size_t f = 0; f < frames; ++f) {
    const auto& o = perFrame[f];
    res.strain[f] = s.strain[first + f];
    res.S2[f] = o.S2;
    res.r[f] = o.r;
    double eta = o.eta_deg;
    while (eta > res.order.eta_deg + 90.0) eta -= 180.0;
    while (eta <= res.order.eta_deg - 90.0) eta += 180.0;
    res.eta_deg[f] = eta;
    res.S4series[f] = frameS4(s, first + f, o.director);
    s4 += frameS4(s, first + f, n);
  }
  res.S4 = s4 / static_cast<double>(frames);
  res.S2_err = stats::BlockAverage::error(res.S2);
  res.S4_err = stats::BlockAverage::error(res.S4series);
  res.eta_deg_err = stats::BlockAverage::error(res.eta_deg);
  res.r_err = stats::BlockAverage::error(res.r);

  // Polar histogram about the window director.
  const auto bins = static_cast<std::size_t>(thetaBins);
  const double width = 0.5 * kPi / static_cast<double>(bins);
  std::vector<double> count(bins, 0.0);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t i = 0; i < s.grains; ++i) {
      const double c = std::min(1.0, std::abs(unit(s, first + f, i).dot(n)));
      const double theta = std::acos(c);
      const auto b = std::min(bins - 1, static_cast<std::size_t>(theta / width));
      count[b] += 1.0;
    }
  const double total = static_cast<double>(frames) * static_cast<double>(s.grains);
  res.theta_edges_deg.resize(bins + 1);
  res.theta_deg.resize(bins);
  res.f_tilde.resize(bins);
  res.f_bar.resize(bins);
  for (std::size_t b = 0; b <= bins; ++b) res.theta_edges_deg[b] = 90.0 * static_cast<double>(b) / static_cast<double>(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const double a = width * static_cast<double>(b), e = width * static_cast<double>(b + 1);
    res.theta_deg[b] = 0.5 * (res.theta_edges_deg[b] + res.theta_edges_deg[b + 1]);
    res.f_tilde[b] = count[b] / (total * width);
    res.f_bar[b] = count[b] / (total * 4.0 * kPi * (std::cos(a) - std::cos(e)));
  }
  return res;
}

}  // namespace granlc::dem

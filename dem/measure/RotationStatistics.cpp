#include "dem/measure/RotationStatistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Dense>

#include "core/Error.hpp"
#include "stats/BlockAverage.hpp"

namespace granlc::dem {

double RotationStatistics::foldedAzimuthDeg(double ux, double uy) {
  double t = std::atan2(uy, ux) * 180.0 / std::numbers::pi;  // (−180, 180]
  if (t >= 90.0) t -= 180.0;
  if (t < -90.0) t += 180.0;
  if (t >= 90.0) t = -90.0;  // rounding guard
  return t;
}

namespace {

// Per bin b and frame f (index b·frames + f): the sum of −2 (u × u̇)_z and the sample count;
// per bin the number of distinct grains that visited it.
struct BinnedRates {
  std::vector<double> sum, cnt;
  std::vector<std::size_t> grainsIn;
};

std::size_t binOf(const Eigen::Vector3d& u, std::size_t nb, double width) {
  return std::min(nb - 1, static_cast<std::size_t>((RotationStatistics::foldedAzimuthDeg(u.x(), u.y()) + 90.0) / width));
}

// Every grain of frames [first, first + frames) into its azimuth bin; the per-frame means of
// ω̃ (from ω_z and from the axis rotation) into res.
BinnedRates binFrames(const SnapshotSeries& s, std::size_t first, std::size_t frames, std::size_t nb, double width,
                      RotationStatisticsResult& res) {
  BinnedRates r{std::vector<double>(nb * frames, 0.0), std::vector<double>(nb * frames, 0.0),
                std::vector<std::size_t>(nb, 0)};
  std::vector<char> visited(nb * s.grains, 0);  // grain i was in bin b
  res.frame_omega_tilde.resize(frames);
  res.frame_omega_tilde_axis.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    double wz = 0.0, wzAxis = 0.0;
    for (std::size_t i = 0; i < s.grains; ++i) {
      const float* pu = s.u(first + f, i);
      const float* pw = s.w(first + f, i);
      Eigen::Vector3d u(pu[0], pu[1], pu[2]);
      const Eigen::Vector3d w(pw[0], pw[1], pw[2]);
      const double norm = u.norm();
      if (!std::isfinite(norm) || norm == 0.0 || !w.allFinite())
        throw InputError("rotation statistics: grain " + std::to_string(i) + " of frame " +
                         std::to_string(first + f) + " has a zero or non-finite orientation or angular velocity");
      u /= norm;
      const double axisZ = w.z() - w.dot(u) * u.z();  // (u × u̇)_z = ω_z − (ω·u) u_z
      wz += w.z();
      wzAxis += axisZ;
      const auto b = binOf(u, nb, width);
      r.sum[b * frames + f] += -2.0 * axisZ;
      r.cnt[b * frames + f] += 1.0;
      if (!visited[b * s.grains + i]) {
        visited[b * s.grains + i] = 1;
        ++r.grainsIn[b];
      }
    }
    res.frame_omega_tilde[f] = -2.0 * wz / static_cast<double>(s.grains);
    res.frame_omega_tilde_axis[f] = -2.0 * wzAxis / static_cast<double>(s.grains);
  }
  return r;
}

// One frame: the error of bin b's mean m over its sn samples, the samples being the only
// replicates.
double singleFrameError(const SnapshotSeries& s, std::size_t first, std::size_t b, std::size_t nb, double width,
                        double m, double sn) {
  double ss = 0.0;
  for (std::size_t i = 0; i < s.grains; ++i) {
    const float* pu = s.u(first, i);
    const float* pw = s.w(first, i);
    Eigen::Vector3d u(pu[0], pu[1], pu[2]);
    u.normalize();
    const Eigen::Vector3d w(pw[0], pw[1], pw[2]);
    if (binOf(u, nb, width) != b) continue;
    const double x = -2.0 * (w.z() - w.dot(u) * u.z());
    ss += (x - m) * (x - m);
  }
  return std::sqrt(ss / (sn * (sn - 1.0)));
}

// Bin b's pooled mean, count and error into res (RotationStatistics.hpp); z: scratch of
// one value per frame.
void profileBin(const SnapshotSeries& s, std::size_t first, std::size_t frames, std::size_t b, std::size_t nb,
                double width, const BinnedRates& r, std::vector<double>& z, RotationStatisticsResult& res) {
  res.theta_deg[b] = 0.5 * (res.theta_edges_deg[b] + res.theta_edges_deg[b + 1]);
  double sx = 0.0, sn = 0.0;
  for (std::size_t f = 0; f < frames; ++f) {
    sx += r.sum[b * frames + f];
    sn += r.cnt[b * frames + f];
  }
  res.count[b] = static_cast<std::int64_t>(sn);
  if (sn == 0.0) return;
  const double m = sx / sn;
  res.omega_tilde_profile[b] = m;
  if (sn < 2.0) return;
  const double nbar = sn / static_cast<double>(frames);
  std::size_t occupied = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    z[f] = (r.sum[b * frames + f] - m * r.cnt[b * frames + f]) / nbar;
    occupied += r.cnt[b * frames + f] > 0;
  }
  if (frames < 2) {
    res.omega_tilde_profile_err[b] = singleFrameError(s, first, b, nb, width, m, sn);
    return;
  }
  // samples in too few frames or from too few grains (one grain passing through, or a
  // rattler without contacts whose ω stays constant): no estimate of the scatter
  if (occupied < RotationStatistics::kMinFramesForError || r.grainsIn[b] < RotationStatistics::kMinGrainsForError)
    return;
  // never below the uncorrelated (level-0) error: for a bin visited in bursts (a grain
  // staying a few consecutive frames) the blocks that hold a whole burst have means near
  // zero, and the blocking error falls far below it (RotationStatistics.hpp)
  const auto ba = stats::BlockAverage::compute(z);
  res.omega_tilde_profile_err[b] = ba.levelError.empty() ? ba.error : std::max(ba.error, ba.levelError.front());
}

}  // namespace

RotationStatisticsResult RotationStatistics::compute(const SnapshotSeries& s, std::size_t first, std::size_t last,
                                                     int bins) {
  if (bins < 1) throw ParameterError("profile-bins", ">= 1", std::to_string(bins));
  if (s.grains == 0) throw InputError("rotation statistics: the snapshots have no grains");
  if (s.omega.size() != s.frames() * s.grains * 3 || s.orientation.size() != s.omega.size())
    throw InputError("rotation statistics: the snapshots need orientations and angular velocities of " +
                     std::to_string(s.frames()) + " frames of " + std::to_string(s.grains) + " grains");
  if (first >= last || last > s.frames())
    throw InputError("rotation statistics: empty or invalid frame range [" + std::to_string(first) + ", " +
                     std::to_string(last) + ") of " + std::to_string(s.frames()) + " frames");

  const std::size_t frames = last - first;
  const auto nb = static_cast<std::size_t>(bins);
  const double width = 180.0 / static_cast<double>(nb);
  RotationStatisticsResult res;
  const BinnedRates binned = binFrames(s, first, frames, nb, width, res);
  const auto a = stats::BlockAverage::compute(res.frame_omega_tilde);
  const auto ax = stats::BlockAverage::compute(res.frame_omega_tilde_axis);
  res.omega_tilde = a.mean;
  res.omega_tilde_err = a.error;
  res.omega_tilde_axis = ax.mean;
  res.omega_tilde_axis_err = ax.error;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  res.theta_edges_deg.resize(nb + 1);
  for (std::size_t b = 0; b <= nb; ++b) res.theta_edges_deg[b] = -90.0 + width * static_cast<double>(b);
  res.theta_deg.resize(nb);
  res.omega_tilde_profile.assign(nb, nan);
  res.omega_tilde_profile_err.assign(nb, nan);
  res.count.assign(nb, 0);
  std::vector<double> z(frames);
  for (std::size_t b = 0; b < nb; ++b) profileBin(s, first, frames, b, nb, width, binned, z, res);
  return res;
}

}  // namespace granlc::dem

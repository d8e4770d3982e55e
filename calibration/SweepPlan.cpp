#include "calibration/SweepPlan.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/Error.hpp"
#include "io/H5Input.hpp"

namespace granlc::calibration {

SweepPlan::SweepPlan(std::vector<double> alphas, std::vector<double> mus, std::string dir) {
  if (alphas.empty()) throw ParameterError("alphas", "a non-empty list of aspect ratios >= 1", "[]");
  if (mus.empty()) throw ParameterError("mus", "a non-empty list of friction coefficients in [0, 100]", "[]");
  std::set<double> seenA(alphas.begin(), alphas.end()), seenM(mus.begin(), mus.end());
  if (seenA.size() != alphas.size()) throw ParameterError("alphas", "distinct values", "a repeated value");
  if (seenM.size() != mus.size()) throw ParameterError("mus", "distinct values", "a repeated value");
  for (double a : alphas)
    if (!(a >= 1.0) || !std::isfinite(a)) throw ParameterError("alphas", "values >= 1", fmt::format("{}", a));
  for (double m : mus)
    if (!(m >= 0.0 && m <= 100.0)) throw ParameterError("mus", "values in [0, 100]", fmt::format("{}", m));
  for (double a : alphas)
    for (double m : mus) {
      SweepPoint p;
      p.index = points_.size();
      p.alpha = a;
      p.mu = m;
      p.file = (std::filesystem::path(dir) / fmt::format("alpha{:g}_mu{:g}.h5", a, m)).string();
      points_.push_back(p);
    }
}

std::vector<SweepPoint> SweepPlan::pointsOfRank(int rank, int size) const {
  std::vector<SweepPoint> v;
  for (const auto& p : points_)
    if (static_cast<int>(p.index % static_cast<std::size_t>(size)) == rank) v.push_back(p);
  return v;
}

bool SweepPlan::finished(const std::string& file) {
  if (!std::filesystem::exists(file)) return false;
  try {
    io::H5Input in(file);
    return in.hasAttribute("/config", "command") && in.attributeString("/config", "command") == "dem" &&
           in.isDataset("/observables/S2");
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace granlc::calibration

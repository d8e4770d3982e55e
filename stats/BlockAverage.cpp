#include "stats/BlockAverage.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <gsl/gsl_cdf.h>

#include "core/Error.hpp"

namespace granlc::stats {

namespace {

void checkInput(const std::vector<double>& x, const BlockAverage::Options& options) {
  if (x.empty()) throw InputError("block average: empty series");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw InputError("block average: value " + std::to_string(i) + " is not finite");
  if (!(options.significance > 0.0 && options.significance < 1.0))
    throw ParameterError("block average significance", "in (0, 1)", std::to_string(options.significance));
  if (options.minBlocks < 2)
    throw ParameterError("block average minBlocks", ">= 2", std::to_string(options.minBlocks));
}

// Per blocking level with at least minBlocks blocks: n_k, s_k² (1/n normalised), γ_k
// (lag-1 autocovariance, 1/n normalised); e_k and its scatter go into res.
struct Levels {
  std::vector<std::size_t> nk;
  std::vector<double> s2, g1;
};

Levels blockingLevels(const std::vector<double>& x, std::size_t minBlocks, BlockAverage::Result& res) {
  Levels lv;
  std::vector<double> level = x;
  while (level.size() >= minBlocks) {
    const std::size_t n = level.size();
    const double mu = std::accumulate(level.begin(), level.end(), 0.0) / static_cast<double>(n);
    double ss = 0.0, gg = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = level[i] - mu;
      ss += d * d;
      if (i + 1 < n) gg += d * (level[i + 1] - mu);
    }
    lv.nk.push_back(n);
    lv.s2.push_back(ss / static_cast<double>(n));
    lv.g1.push_back(gg / static_cast<double>(n));
    const double nd = static_cast<double>(n);
    res.levelError.push_back(std::sqrt(ss / (nd * (nd - 1.0))));
    res.levelErrorError.push_back(res.levelError.back() / std::sqrt(2.0 * (nd - 1.0)));
    std::vector<double> next(n / 2);
    for (std::size_t i = 0; i < n / 2; ++i) next[i] = 0.5 * (level[2 * i] + level[2 * i + 1]);
    level.swap(next);
  }
  return lv;
}

// Jonsson's M test: the smallest level k with M_k below the χ² quantile (converged), else
// the last level; its error into res.
void chooseLevel(const Levels& lv, double significance, BlockAverage::Result& res) {
  const std::size_t levels = lv.nk.size();
  // M_k from the top level down.
  std::vector<double> M(levels, 0.0);
  double acc = 0.0;
  for (std::size_t j = levels; j-- > 0;) {
    const double ratio = lv.s2[j] > 0.0 ? lv.g1[j] / lv.s2[j] : 0.0;
    acc += static_cast<double>(lv.nk[j]) * ratio * ratio;
    M[j] = acc;
  }
  std::size_t chosen = levels - 1;
  for (std::size_t k = 0; k < levels; ++k) {
    const double q = gsl_cdf_chisq_Pinv(1.0 - significance, static_cast<double>(levels - k));
    if (M[k] < q) {
      chosen = k;
      res.converged = true;
      break;
    }
  }
  res.level = chosen;
  res.blockSize = std::size_t{1} << chosen;
  res.blocks = lv.nk[chosen];
  res.error = res.levelError[chosen];
}

}  // namespace

BlockAverage::Result BlockAverage::compute(const std::vector<double>& x, const Options& options) {
  checkInput(x, options);
  Result res;
  res.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  if (x.size() < 2) {
    res.error = std::numeric_limits<double>::quiet_NaN();
    res.blocks = 1;
    return res;
  }
  const Levels lv = blockingLevels(x, std::max<std::size_t>(options.minBlocks, 2), res);
  if (lv.nk.empty()) {
    // Fewer values than minBlocks: only the naive error is available.
    const double nd = static_cast<double>(x.size());
    double ss = 0.0;
    for (double v : x) ss += (v - res.mean) * (v - res.mean);
    res.error = std::sqrt(ss / (nd * (nd - 1.0)));
    res.blocks = x.size();
    return res;
  }
  // A constant series: no fluctuation at all.
  if (lv.s2[0] == 0.0) {
    res.error = 0.0;
    res.blocks = lv.nk[0];
    res.converged = true;
    return res;
  }
  chooseLevel(lv, options.significance, res);
  return res;
}

}  // namespace granlc::stats

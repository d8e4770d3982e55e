#include "stats/InitialDecayRate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <set>
#include <string>

#include <Eigen/Dense>

#include "core/Error.hpp"
#include "stats/BlockAverage.hpp"

namespace granlc::stats {
namespace {

const char* kContext = "initial decay rate";

void requireFiniteVector(const std::vector<double>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(std::string(kContext) + ": " + what + "[" + std::to_string(i) + "] is not finite");
}

// (c0, s) by least squares for a given κ; the residual sum of squares.
struct Linear {
  double c0 = 0.0, s = 0.0, rss = std::numeric_limits<double>::infinity();
};

Linear solveLinear(const std::vector<double>& x, const std::vector<double>& c, double kappa) {
  // C = c0 − s b: regress C on (1, b).
  const double n = static_cast<double>(x.size());
  double sb = 0.0, sc = 0.0;
  std::vector<double> b(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    b[i] = InitialDecayRate::basis(kappa, x[i]);
    sb += b[i];
    sc += c[i];
  }
  const double mb = sb / n, mc = sc / n;
  double sbb = 0.0, sbc = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sbb += (b[i] - mb) * (b[i] - mb);
    sbc += (b[i] - mb) * (c[i] - mc);
  }
  Linear l;
  if (!(sbb > 0.0)) return l;
  const double slope = sbc / sbb;  // dC/db = −s
  l.s = -slope;
  l.c0 = mc - slope * mb;
  double rss = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = c[i] - (l.c0 + slope * b[i]);
    rss += r * r;
  }
  l.rss = rss;
  return l;
}

double jackknifeError(const std::vector<double>& v) {
  double m = 0.0;
  for (double q : v) m += q;
  m /= static_cast<double>(v.size());
  double s2 = 0.0;
  for (double q : v) s2 += (q - m) * (q - m);
  const double k = static_cast<double>(v.size());
  return std::sqrt((k - 1.0) / k * s2);
}

// The first lag index (0-based) at which the increment of the decay stops growing.
std::size_t ballisticEnd(const std::vector<double>& c) {
  double prev = 1.0, lastIncrement = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double inc = prev - c[i];
    if (inc < lastIncrement) return i - 1;
    lastIncrement = inc;
    prev = c[i];
  }
  return c.size() - 1;
}

// ∂E/∂κ.
double basisDerivative(double kappa, double x) {
  const double q = kappa * x;
  if (std::abs(q) < 1e-4) return -0.5 * x * x + kappa * x * x * x / 3.0;
  return (x * std::exp(-q) - InitialDecayRate::basis(kappa, x)) / kappa;
}

// The linear influence of each lag's mean on the rate: ∂r/∂C_j = ∇_p r · (JᵀJ)⁻¹ Jᵀ at the
// fit, J_jk = ∂model(x_j)/∂(c0, s, κ)_k (the least-squares solution's first-order response
// to its data).
std::vector<double> rateInfluence(const std::vector<double>& x, const InitialDecayRate::LocalFit& f) {
  const auto m = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd J(m, 3);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double xj = x[static_cast<std::size_t>(j)];
    J(j, 0) = 1.0;
    J(j, 1) = -InitialDecayRate::basis(f.kappa, xj);
    J(j, 2) = -f.s * basisDerivative(f.kappa, xj);
  }
  Eigen::Vector3d grad(f.c0 > 1.0 ? -f.kappa : 0.0, 1.0, -std::max(f.c0 - 1.0, 0.0));
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  const Eigen::VectorXd w = J * JtJ.completeOrthogonalDecomposition().solve(grad);
  return std::vector<double>(w.data(), w.data() + m);
}

}  // namespace

double InitialDecayRate::rateOf(const LocalFit& f) { return f.s - std::max(0.0, f.c0 - 1.0) * f.kappa; }

double InitialDecayRate::delayOf(const LocalFit& f) {
  if (!(f.c0 > 1.0)) return 0.0;
  // c0 − s E(κ, δ) = 1.
  const double e = (f.c0 - 1.0) / f.s;  // E(κ, δ)
  if (std::abs(f.kappa * e) < 1e-12) return e;
  const double arg = 1.0 - f.kappa * e;
  return arg > 0.0 ? -std::log(arg) / f.kappa : std::numeric_limits<double>::infinity();
}

double InitialDecayRate::basis(double kappa, double x) {
  const double q = kappa * x;
  if (std::abs(q) < 1e-8) return x * (1.0 - 0.5 * q);
  return -std::expm1(-q) / kappa;
}

std::vector<double> InitialDecayRate::meanCurve(const WindowData& d) {
  std::vector<double> c(d.x.size(), 0.0);
  for (std::size_t a = 0; a < d.x.size(); ++a) {
    double acc = 0.0;
    for (std::size_t b = 0; b < d.origins; ++b) acc += d.perOrigin[a * d.origins + b];
    c[a] = acc / static_cast<double>(d.origins);
  }
  return c;
}

InitialDecayRate::LocalFit InitialDecayRate::fitLocal(const std::vector<double>& x, const std::vector<double>& c,
                                                      const Options& opt) {
  if (x.size() != c.size())
    throw InputError(std::string(kContext) + ": lag and C have different lengths (" + std::to_string(x.size()) +
                     " and " + std::to_string(c.size()) + ")");
  if (x.size() < 3)
    throw InputError(std::string(kContext) + ": too few points (" + std::to_string(x.size()) +
                     ") for (c0, s, kappa); need at least 3");
  requireFiniteVector(x, "lag");
  requireFiniteVector(c, "C");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] > 0.0) || (i > 0 && !(x[i] > x[i - 1])))
      throw InputError(std::string(kContext) + ": lags must be positive and increasing (lag[" + std::to_string(i) +
                       "] = " + std::to_string(x[i]) + ")");
  const double xh = x.back();
  // Grid over q = κ x_hi, then golden section in the best cell.
  const int grid = 341;
  const double dq = (opt.qMax - opt.qMin) / (grid - 1);
  int best = 0;
  double bestRss = std::numeric_limits<double>::infinity();
  for (int k = 0; k < grid; ++k) {
    const double r = solveLinear(x, c, (opt.qMin + dq * k) / xh).rss;
    if (r < bestRss) {
      bestRss = r;
      best = k;
    }
  }
  double lo = opt.qMin + dq * std::max(0, best - 1), hi = opt.qMin + dq * std::min(grid - 1, best + 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = solveLinear(x, c, a / xh).rss, fb = solveLinear(x, c, b / xh).rss;
  for (int it = 0; it < 80 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++it) {
    if (fa <= fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = solveLinear(x, c, a / xh).rss;
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = solveLinear(x, c, b / xh).rss;
    }
  }
  double q = 0.5 * (lo + hi);
  // Polish: the root of dRSS/dκ (envelope theorem: ∂RSS/∂κ at the best (c0, s)) by bisection
  // in the golden section's bracket widened to the grid cells around it. A minimum located
  // from function values alone is only known to ~√ε; the root of the derivative to ~ε, so
  // the result does not move with round-off changes of the data.
  auto dRss = [&](double qq) {
    const double k = qq / xh;
    const Linear ll = solveLinear(x, c, k);
    double d = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      d += 2.0 * (c[i] - ll.c0 + ll.s * basis(k, x[i])) * ll.s * basisDerivative(k, x[i]);
    return d;
  };
  {
    double a0 = opt.qMin + dq * std::max(0, best - 1), b0 = opt.qMin + dq * std::min(grid - 1, best + 1);
    double da = dRss(a0), db = dRss(b0);
    if (da < 0.0 && db > 0.0) {
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a0 + b0);
        if (!(m > a0 && m < b0)) break;
        const double dm = dRss(m);
        if (dm < 0.0) a0 = m;
        else b0 = m;
      }
      const double root = 0.5 * (a0 + b0);
      if (solveLinear(x, c, root / xh).rss <= solveLinear(x, c, q / xh).rss * (1.0 + 1e-12)) q = root;
    }
  }
  Linear l = solveLinear(x, c, q / xh);
  const double qGrid = opt.qMin + dq * best;
  if (solveLinear(x, c, qGrid / xh).rss < l.rss) {
    q = qGrid;
    l = solveLinear(x, c, q / xh);
  }
  LocalFit f;
  f.c0 = l.c0;
  f.s = l.s;
  f.kappa = q / xh;
  f.rss = l.rss;
  f.kappaAtBound = best == 0 || best == grid - 1;
  return f;
}

InitialDecayRate::Result InitialDecayRate::selectAndFit(const std::vector<double>& available, const DataFn& data,
                                                        const Options& opt, WindowData& d, LocalFit& f) {
  Result res;
  const std::size_t n = available.size();
  const std::size_t minPts = std::max<std::size_t>(opt.minPoints, 3);
  if (n < minPts) {
    res.message = "too few lags for the initial decay rate (" + std::to_string(n) + "; need at least " +
                  std::to_string(minPts) + ")";
    return res;
  }
  // Start of the window: the end of the ballistic regime, seen in the first lags.
  {
    const std::size_t look = std::min(n, opt.startPoints + minPts) - 1;
    const WindowData head = data(0, look);
    res.first = ballisticEnd(meanCurve(head));
  }
  if (n - res.first < minPts) {
    res.message = "too few lags after the ballistic regime for the initial decay rate (" +
                  std::to_string(n - res.first) + "; need at least " + std::to_string(minPts) + ")";
    return res;
  }
  auto clampLast = [&](std::size_t last, bool& truncated) {
    truncated = false;
    if (last < res.first + minPts - 1) last = res.first + minPts - 1;
    if (last > n - 1) {
      last = n - 1;
      truncated = true;
    }
    return last;
  };
  bool truncated = false;
  std::size_t last = clampLast(res.first + std::max(opt.startPoints, minPts) - 1, truncated);
  std::set<std::size_t> seen;
  std::vector<std::size_t> history;
  for (int it = 0; it < opt.maxIterations; ++it) {
    ++res.iterations;
    d = data(res.first, last);
    f = fitLocal(d.x, meanCurve(d), opt);
    history.push_back(last);
    seen.insert(last);
    std::size_t next = n - 1;
    bool tr = true;
    if (f.kappa > 0.0) {
      const double xEnd = available[res.first] + opt.windowFactor / f.kappa;
      std::size_t k = 0;
      while (k < n && available[k] <= xEnd) ++k;  // lags up to xEnd
      next = clampLast(k == 0 ? 0 : k - 1, tr);
      if (k == n) tr = true;
    } else {
      next = clampLast(n - 1, tr);
      tr = true;
    }
    if (next == last) {
      truncated = tr && last == n - 1;
      break;
    }
    if (seen.count(next)) {
      // A cycle: its shortest window.
      std::size_t shortest = next;
      for (auto h = history.rbegin(); h != history.rend() && *h != next; ++h) shortest = std::min(shortest, *h);
      last = shortest;
      d = data(res.first, last);
      f = fitLocal(d.x, meanCurve(d), opt);
      res.message = "window rule cycled; its shortest window is used";
      truncated = false;
      break;
    }
    last = next;
    if (it + 1 == opt.maxIterations) {
      d = data(res.first, last);
      f = fitLocal(d.x, meanCurve(d), opt);
      res.message = "window rule did not settle in " + std::to_string(opt.maxIterations) + " iterations";
    }
  }
  res.last = last;
  res.truncated = truncated;
  res.x = d.x;
  res.c = meanCurve(d);
  res.points = d.x.size();
  res.origins = d.origins;
  res.x_lo = d.x.front();
  res.x_hi = d.x.back();
  res.rate = rateOf(f);
  res.slope = f.s;
  res.c0 = f.c0;
  res.kappa = f.kappa;
  res.rms_residual = std::sqrt(f.rss / static_cast<double>(d.x.size()));
  res.delay = delayOf(f);
  res.measured = std::isfinite(res.rate);
  if (!res.measured) {
    res.message = "initial decay rate not finite";
    return res;
  }
  return res;
}

InitialDecayRate::Result InitialDecayRate::estimate(const std::vector<double>& available, const DataFn& rawData,
                                                    const Options& opt) {
  // Every window's data once (the jackknife replicates revisit them).
  std::map<std::pair<std::size_t, std::size_t>, WindowData> cache;
  DataFn data = [&](std::size_t a, std::size_t b) -> WindowData {
    const auto key = std::make_pair(a, b);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, rawData(a, b)).first;
    return it->second;
  };
  WindowData d;
  LocalFit f;
  Result res = selectAndFit(available, data, opt, d, f);
  if (!res.measured) return res;
  // Blocking error of the rate's linear influence series over the origins.
  {
    const std::vector<double> w = rateInfluence(d.x, f);
    const std::vector<double> cm = meanCurve(d);
    std::vector<double> psi(d.origins, 0.0);
    for (std::size_t a = 0; a < d.x.size(); ++a)
      for (std::size_t b = 0; b < d.origins; ++b) psi[b] += w[a] * (d.perOrigin[a * d.origins + b] - cm[a]);
    if (d.origins >= 2) {
      const auto ba = BlockAverage::compute(psi);
      res.rate_err_blocking = ba.error;
      res.blockingConverged = ba.converged;
      res.blockSize = ba.blockSize;
    } else {
      res.rate_err_blocking = std::numeric_limits<double>::quiet_NaN();
    }
  }
  // Jackknife over blocks of origins, each replicate choosing its own window by the rule.
  const std::size_t K = std::min(opt.jackknifeBlocks, d.origins);
  std::vector<double> reps;
  if (K >= 2) {
    for (std::size_t g = 0; g < K; ++g) {
      DataFn without = [&](std::size_t a, std::size_t b) {
        const WindowData full = data(a, b);
        const std::size_t lo = g * full.origins / K, hi = (g + 1) * full.origins / K;
        WindowData w;
        w.x = full.x;
        w.origins = full.origins - (hi - lo);
        w.perOrigin.reserve(full.x.size() * w.origins);
        for (std::size_t l = 0; l < full.x.size(); ++l)
          for (std::size_t o = 0; o < full.origins; ++o)
            if (o < lo || o >= hi) w.perOrigin.push_back(full.perOrigin[l * full.origins + o]);
        return w;
      };
      WindowData dj;
      LocalFit fj;
      const Result rj = selectAndFit(available, without, opt, dj, fj);
      if (rj.measured && std::isfinite(rj.rate)) reps.push_back(rj.rate);
    }
  }
  res.jackknifeReplicates = reps.size();
  res.rate_err_jackknife = reps.size() >= 2 ? jackknifeError(reps) : std::numeric_limits<double>::quiet_NaN();
  // The error: the larger of the two (either alone can be optimistic: the jackknife's blocks
  // are correlated with their neighbours, blocking can miss correlations longer than its
  // largest usable block).
  const bool jOk = std::isfinite(res.rate_err_jackknife), bOk = std::isfinite(res.rate_err_blocking);
  res.rate_err = jOk && bOk ? std::max(res.rate_err_jackknife, res.rate_err_blocking)
                 : jOk      ? res.rate_err_jackknife
                 : bOk      ? res.rate_err_blocking
                            : std::numeric_limits<double>::quiet_NaN();
  return res;
}

InitialDecayRate::Result InitialDecayRate::estimate(const std::vector<double>& x, const std::vector<double>& perOrigin,
                                                    std::size_t origins, const Options& options) {
  if (origins == 0 || perOrigin.size() != x.size() * origins)
    throw InputError(std::string(kContext) + ": " + std::to_string(perOrigin.size()) + " per-origin values for " +
                     std::to_string(x.size()) + " lags of " + std::to_string(origins) + " origins");
  requireFiniteVector(perOrigin, "C");
  auto data = [&](std::size_t first, std::size_t last) {
    WindowData d;
    d.origins = origins;
    d.x.assign(x.begin() + static_cast<std::ptrdiff_t>(first), x.begin() + static_cast<std::ptrdiff_t>(last + 1));
    d.perOrigin.assign(perOrigin.begin() + static_cast<std::ptrdiff_t>(first * origins),
                       perOrigin.begin() + static_cast<std::ptrdiff_t>((last + 1) * origins));
    return d;
  };
  return estimate(x, data, options);
}

}  // namespace granlc::stats

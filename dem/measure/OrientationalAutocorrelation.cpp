#include "dem/measure/OrientationalAutocorrelation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "core/Error.hpp"
#include "stats/AutocorrelationFit.hpp"
#include "stats/BlockAverage.hpp"
#include "stats/InitialDecayRate.hpp"

namespace granlc::dem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Fit {
  bool ok = false;
  stats::FitResult r;
  std::string message;
};

Fit fitC(const std::vector<double>& x, const std::vector<double>& c, const std::vector<double>& sigma) {
  Fit f;
  try {
    f.r = stats::AutocorrelationFit::fit(x, c, sigma);
    f.ok = f.r.converged && f.r.values.allFinite();
    if (!f.ok) f.message = "autocorrelation fit did not converge";
  } catch (const std::exception& e) {
    f.message = std::string("autocorrelation fit failed: ") + e.what();
  }
  return f;
}

// The lags ℓ = 1 .. L, or maxLags of them uniformly spaced in [1, L] when L > maxLags.
std::vector<std::size_t> lagsOf(std::size_t L, std::size_t maxLags) {
  std::vector<std::size_t> lags;
  if (L <= maxLags) {
    for (std::size_t l = 1; l <= L; ++l) lags.push_back(l);
  } else {
    for (std::size_t j = 1; j <= maxLags; ++j) {
      const auto l = static_cast<std::size_t>(
          std::llround(static_cast<double>(j) * static_cast<double>(L) / static_cast<double>(maxLags)));
      if (l >= 1 && (lags.empty() || l != lags.back())) lags.push_back(l);
    }
  }
  return lags;
}

// Origins: 0 .. frames − 1 − L, strided to at most maxOrigins.
std::vector<std::size_t> originsOf(std::size_t frames, std::size_t L, std::size_t maxOrigins) {
  const std::size_t originRange = frames - L;  // ≥ 1
  const std::size_t stride = (originRange + maxOrigins - 1) / maxOrigins;
  std::vector<std::size_t> origins;
  for (std::size_t o = 0; o < originRange; o += stride) origins.push_back(o);
  return origins;
}

// The orientations of frames [first, last), normalised in the frames that are used (an
// origin or an origin plus a lag; float, the norm in double).
std::vector<float> unitOrientations(const SnapshotSeries& s, std::size_t first, std::size_t last,
                                    const std::vector<std::size_t>& lags, const std::vector<std::size_t>& origins) {
  const std::size_t frames = last - first;
  const std::size_t N = s.grains;
  std::vector<char> used(frames, 0);
  for (std::size_t o : origins) {
    used[o] = 1;
    for (std::size_t l : lags) used[o + l] = 1;
  }
  std::vector<float> unit(s.orientation.begin() + static_cast<std::ptrdiff_t>(first * N * 3),
                          s.orientation.begin() + static_cast<std::ptrdiff_t>(last * N * 3));
  for (std::size_t f = 0; f < frames; ++f) {
    if (!used[f]) continue;
    for (std::size_t i = 0; i < N; ++i) {
      float* p = &unit[(f * N + i) * 3];
      const double n = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
      if (!std::isfinite(n) || n == 0.0)
        throw InputError("orientational autocorrelation: orientation of grain " + std::to_string(i) +
                         " in frame " + std::to_string(first + f) + " is zero or not finite");
      for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(p[c] / n);
    }
  }
  return unit;
}

// Per-origin values c[ℓ][o] = (1/N) Σ_i (u_i(o)·u_i(o + ℓ))², row-major (lag, origin).
std::vector<double> perOriginValues(const std::vector<float>& unit, std::size_t N, const std::vector<std::size_t>& lags,
                                    const std::vector<std::size_t>& origins) {
  const std::size_t nl = lags.size(), no = origins.size();
  std::vector<double> perOrigin(nl * no);
  for (std::size_t a = 0; a < nl; ++a)
    for (std::size_t b = 0; b < no; ++b) {
      const float* u0 = &unit[origins[b] * N * 3];
      const float* u1 = &unit[(origins[b] + lags[a]) * N * 3];
      double acc = 0.0;
      for (std::size_t i = 0; i < N; ++i) {
        const float d = u0[3 * i] * u1[3 * i] + u0[3 * i + 1] * u1[3 * i + 1] + u0[3 * i + 2] * u1[3 * i + 2];
        acc += static_cast<double>(d * d);
      }
      perOrigin[a * no + b] = acc / static_cast<double>(N);
    }
  return perOrigin;
}

// The points the fit sees (lag 0 excepted): mean strain lag x, C and its block error sigma
// (sigmaOk: every error positive and finite).
struct Curve {
  std::vector<double> x, c, sigma;
  bool sigmaOk = true;
};

// C(Δγ) averaged over the origins with block-average errors, into res (lag 0 first) and
// the returned fit points.
Curve averageOverOrigins(const SnapshotSeries& s, std::size_t first, const std::vector<std::size_t>& lags,
                         const std::vector<std::size_t>& origins, const std::vector<double>& perOrigin,
                         AutocorrelationResult& res) {
  const std::size_t nl = lags.size(), no = origins.size();
  res.dgamma.push_back(0.0);
  res.C.push_back(1.0);
  res.C_err.push_back(0.0);
  res.lagFrames.push_back(0);
  Curve curve;
  for (std::size_t a = 0; a < nl; ++a) {
    double dg = 0.0;
    for (std::size_t o : origins) dg += s.strain[first + o + lags[a]] - s.strain[first + o];
    dg /= static_cast<double>(no);
    const std::vector<double> series(perOrigin.begin() + static_cast<std::ptrdiff_t>(a * no),
                                     perOrigin.begin() + static_cast<std::ptrdiff_t>((a + 1) * no));
    const auto ba = stats::BlockAverage::compute(series);
    res.dgamma.push_back(dg);
    res.C.push_back(ba.mean);
    res.C_err.push_back(ba.error);
    res.lagFrames.push_back(lags[a]);
    curve.x.push_back(dg);
    curve.c.push_back(ba.mean);
    curve.sigma.push_back(ba.error);
    if (!(ba.error > 0.0) || !std::isfinite(ba.error)) curve.sigmaOk = false;
  }
  return curve;
}

// The main fit's parameters, fitted curve, rms residual and reduced χ² into res.
void storeFit(const Fit& main, bool sigmaOk, std::size_t nl, AutocorrelationResult& res) {
  res.fitted = true;
  res.converged = main.r.converged;
  res.A_inf = main.r.value("A_inf");
  res.gamma_r = main.r.value("gamma_r");
  res.dr_exp = main.r.value("D_r");
  res.A_inf_fit_err = main.r.error("A_inf");
  res.gamma_r_fit_err = main.r.error("gamma_r");
  res.dr_exp_fit_err = main.r.error("D_r");
  double ss = 0.0, chi2 = 0.0;
  for (std::size_t k = 0; k < res.C.size(); ++k) {
    res.C_fit[k] = stats::AutocorrelationFit::model(res.dgamma[k], res.A_inf, res.gamma_r);
    if (k == 0) continue;
    const double d = res.C[k] - res.C_fit[k];
    ss += d * d;
    if (res.C_err[k] > 0.0) chi2 += d * d / (res.C_err[k] * res.C_err[k]);
  }
  res.rms_residual = std::sqrt(ss / static_cast<double>(nl));
  res.reduced_chi2 = sigmaOk ? chi2 / static_cast<double>(nl - 2) : kNaN;
}

// Jackknife standard error sqrt((k − 1)/k Σ (q − mean)²) of k replicates.
double jackknifeError(const std::vector<double>& v) {
  double m = 0.0;
  for (double q : v) m += q;
  m /= static_cast<double>(v.size());
  double s2 = 0.0;
  for (double q : v) s2 += (q - m) * (q - m);
  const double k = static_cast<double>(v.size());
  return std::sqrt((k - 1.0) / k * s2);
}

// Delete-one-block jackknife over K contiguous blocks of origins: the errors of A∞, γ_r
// and D̃_r into res when at least two replicate fits succeed.
void jackknife(const Curve& curve, const std::vector<double>& perOrigin, std::size_t nl, std::size_t no,
               std::size_t K, AutocorrelationResult& res) {
  std::vector<double> jA, jG, jD;
  for (std::size_t g = 0; g < K; ++g) {
    const std::size_t lo = g * no / K, hi = (g + 1) * no / K;
    std::vector<double> cj(nl);
    for (std::size_t a = 0; a < nl; ++a) {
      double acc = 0.0;
      for (std::size_t b = 0; b < no; ++b)
        if (b < lo || b >= hi) acc += perOrigin[a * no + b];
      cj[a] = acc / static_cast<double>(no - (hi - lo));
    }
    const Fit f = fitC(curve.x, cj, curve.sigma);
    if (!f.ok) continue;
    jA.push_back(f.r.value("A_inf"));
    jG.push_back(f.r.value("gamma_r"));
    jD.push_back(f.r.value("D_r"));
  }
  res.jackknifeReplicates = jD.size();
  if (jD.size() >= 2) {
    res.A_inf_err = jackknifeError(jA);
    res.gamma_r_err = jackknifeError(jG);
    res.dr_exp_err = jackknifeError(jD);
  }
}

// D̃_r from the initial decay rate of C (docs/rotational-diffusion.md): the window rule of
// stats/InitialDecayRate over the lags 1 .. L, each window with its own time origins (every
// origin from which the window's longest lag stays inside the series, strided to at most
// maxOrigins), so the estimate does not depend on L unless the window reaches it.
void initialRate(const SnapshotSeries& s, std::size_t first, std::size_t last, std::size_t L,
                 const AutocorrelationOptions& opt, AutocorrelationResult& res) {
  const std::size_t frames = last - first, N = s.grains;
  InitialRateResult& ir = res.initialRate;
  if (L < 1) {
    ir.message = "window too short for the initial decay rate (no lag)";
    return;
  }
  // Unit orientations, normalised on first use (a frame no window uses is never read).
  std::vector<float> unit(s.orientation.begin() + static_cast<std::ptrdiff_t>(first * N * 3),
                          s.orientation.begin() + static_cast<std::ptrdiff_t>(last * N * 3));
  std::vector<char> normalised(frames, 0);
  auto normalise = [&](std::size_t f) {
    if (normalised[f]) return;
    normalised[f] = 1;
    for (std::size_t i = 0; i < N; ++i) {
      float* p = &unit[(f * N + i) * 3];
      const double n = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
      if (!std::isfinite(n) || n == 0.0)
        throw InputError("orientational autocorrelation: orientation of grain " + std::to_string(i) + " in frame " +
                         std::to_string(first + f) + " is zero or not finite");
      for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(p[c] / n);
    }
  };
  const double spacing = (s.strain[last - 1] - s.strain[first]) / static_cast<double>(frames - 1);
  std::vector<double> available(L);
  for (std::size_t l = 1; l <= L; ++l) available[l - 1] = static_cast<double>(l) * spacing;
  // (1/N) Σ_i (u_i(o)·u_i(o + ℓ))² of every (ℓ, o) computed so far (windows share most).
  std::unordered_map<std::uint64_t, double> computed;
  // Window [a, b] of available lags: frame lags a+1 .. b+1 (at most maxLags of them, uniformly).
  auto data = [&](std::size_t a, std::size_t b) {
    const std::size_t lo = a + 1, hi = b + 1, count = hi - lo + 1;
    std::vector<std::size_t> lags;
    if (count <= opt.maxLags) {
      for (std::size_t l = lo; l <= hi; ++l) lags.push_back(l);
    } else {
      for (std::size_t j = 0; j < opt.maxLags; ++j) {
        const auto l = lo + static_cast<std::size_t>(std::llround(static_cast<double>(j) * static_cast<double>(count - 1) /
                                                                 static_cast<double>(opt.maxLags - 1)));
        if (lags.empty() || l != lags.back()) lags.push_back(l);
      }
    }
    const std::vector<std::size_t> origins = originsOf(frames, hi, opt.maxOrigins);
    for (std::size_t o : origins) {
      normalise(o);
      for (std::size_t l : lags) normalise(o + l);
    }
    stats::InitialDecayRate::WindowData d;
    d.origins = origins.size();
    d.perOrigin.resize(lags.size() * origins.size());
    for (std::size_t j = 0; j < lags.size(); ++j)
      for (std::size_t k = 0; k < origins.size(); ++k) {
        const std::uint64_t key = static_cast<std::uint64_t>(lags[j]) * frames + origins[k];
        auto it = computed.find(key);
        if (it == computed.end()) {
          const float* u0 = &unit[origins[k] * N * 3];
          const float* u1 = &unit[(origins[k] + lags[j]) * N * 3];
          double acc = 0.0;
          for (std::size_t i = 0; i < N; ++i) {
            const float dt = u0[3 * i] * u1[3 * i] + u0[3 * i + 1] * u1[3 * i + 1] + u0[3 * i + 2] * u1[3 * i + 2];
            acc += static_cast<double>(dt * dt);
          }
          it = computed.emplace(key, acc / static_cast<double>(N)).first;
        }
        d.perOrigin[j * origins.size() + k] = it->second;
      }
    for (std::size_t l : lags) {
      double dg = 0.0;
      for (std::size_t o : origins) dg += s.strain[first + o + l] - s.strain[first + o];
      d.x.push_back(dg / static_cast<double>(origins.size()));
    }
    return d;
  };
  stats::InitialDecayRate::Options o;
  o.jackknifeBlocks = opt.jackknifeBlocks;
  o.windowFactor = opt.initialRateWindowFactor;
  try {
    const auto r = stats::InitialDecayRate::estimate(available, data, o);
    ir.message = r.message;
    if (!r.measured) return;
    ir.measured = true;
    ir.rate = r.rate;
    ir.rate_err = r.rate_err;
    ir.intercept = r.c0;
    ir.slope = r.slope;
    ir.delay = r.delay;
    ir.kappa = r.kappa;
    ir.rms_residual = r.rms_residual;
    ir.window_start = r.x_lo;
    ir.window_end = r.x_hi;
    ir.lag_first = r.first + 1;
    ir.lag_last = r.last + 1;
    ir.points = r.points;
    ir.origins = r.origins;
    ir.jackknifeReplicates = r.jackknifeReplicates;
    ir.iterations = r.iterations;
    ir.truncated = r.truncated;
    ir.windowFactor = o.windowFactor;
    ir.dgamma = r.x;
    ir.C = r.c;
    for (double x : r.x) ir.C_local.push_back(stats::InitialDecayRate::model(x, r.c0, r.slope, r.kappa));
    res.dr = r.rate / 4.0;
    res.dr_err = r.rate_err / 4.0;
    if (r.truncated)
      ir.message = "the window rule reached the largest lag (acf-max-lag-fraction): the window is truncated";
  } catch (const std::exception& e) {
    ir.message = std::string("initial decay rate failed: ") + e.what();
  }
}

}  // namespace

void OrientationalAutocorrelation::validate(const AutocorrelationOptions& o) {
  if (!(o.maxLagFraction > 0.0 && o.maxLagFraction < 1.0))
    throw ParameterError("acf-max-lag-fraction", "in (0, 1)", std::to_string(o.maxLagFraction));
  if (o.maxLags < 4) throw ParameterError("acf-max-lags", ">= 4", std::to_string(o.maxLags));
  if (o.maxOrigins < 1) throw ParameterError("acf-max-origins", ">= 1", std::to_string(o.maxOrigins));
  if (!(o.initialRateWindowFactor > 0.0 && o.initialRateWindowFactor <= 10.0))
    throw ParameterError("initial-rate window factor", "in (0, 10]", std::to_string(o.initialRateWindowFactor));
}

AutocorrelationResult OrientationalAutocorrelation::compute(const SnapshotSeries& s, std::size_t first,
                                                            std::size_t last, const AutocorrelationOptions& opt) {
  validate(opt);
  if (s.grains == 0) throw InputError("orientational autocorrelation: the snapshots have no grains");
  if (first >= last || last > s.frames() || s.orientation.size() != s.frames() * s.grains * 3)
    throw InputError("orientational autocorrelation: empty or invalid frame range [" + std::to_string(first) +
                     ", " + std::to_string(last) + ") of " + std::to_string(s.frames()) + " frames");
  AutocorrelationResult res;
  res.A_inf = res.gamma_r = res.dr_exp = res.dr = kNaN;
  res.A_inf_err = res.gamma_r_err = res.dr_exp_err = res.dr_err = kNaN;
  res.A_inf_fit_err = res.gamma_r_fit_err = res.dr_exp_fit_err = kNaN;
  res.reduced_chi2 = res.rms_residual = kNaN;

  const std::size_t frames = last - first;
  const auto L = static_cast<std::size_t>(std::floor(opt.maxLagFraction * static_cast<double>(frames - 1)));
  const std::vector<std::size_t> lags = lagsOf(L, opt.maxLags);
  const std::vector<std::size_t> origins = originsOf(frames, L, opt.maxOrigins);
  res.origins = origins.size();
  const std::vector<float> unit = unitOrientations(s, first, last, lags, origins);
  const std::vector<double> perOrigin = perOriginValues(unit, s.grains, lags, origins);
  Curve curve = averageOverOrigins(s, first, lags, origins, perOrigin, res);

  initialRate(s, first, last, L, opt, res);

  const std::size_t nl = lags.size(), no = origins.size();
  res.C_fit.assign(res.C.size(), kNaN);
  if (nl < 4) {
    res.message = "window too short for the autocorrelation fit (" + std::to_string(nl) +
                  " lags; need at least 4: more frames or a larger acf-max-lag-fraction)";
    return res;
  }
  if (!curve.sigmaOk) curve.sigma.clear();
  const Fit main = fitC(curve.x, curve.c, curve.sigma);
  if (!main.ok) {
    res.message = main.message;
    return res;
  }
  storeFit(main, curve.sigmaOk, nl, res);
  const std::size_t K = std::min(opt.jackknifeBlocks, no);
  if (K >= 2) jackknife(curve, perOrigin, nl, no, K, res);
  if (!(res.dr_exp_err >= 0.0)) {
    res.A_inf_err = res.A_inf_fit_err;
    res.gamma_r_err = res.gamma_r_fit_err;
    res.dr_exp_err = res.dr_exp_fit_err;
    res.message = "jackknife unavailable; errors are the fit's own (optimistic)";
  }
  return res;
}

}  // namespace granlc::dem

#include "dem/measure/SteadyWindow.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/Error.hpp"
#include "stats/BlockAverage.hpp"

namespace granlc::dem {
namespace {

void checkColumns(const TimeSeriesColumns& series) {
  const auto it = series.find("strain");
  if (it == series.end()) throw InputError("steady window: the time series has no 'strain' column");
  for (const auto& [name, col] : series)
    if (col.size() != it->second.size())
      throw InputError(fmt::format("steady window: time-series column '{}' has {} samples, 'strain' has {}", name,
                                   col.size(), it->second.size()));
}

}  // namespace

SteadyWindowResult SteadyWindow::find(const TimeSeriesColumns& series, const SteadyWindowOptions& o) {
  SteadyWindowResult res;
  if (o.mode == SteadyWindowOptions::Mode::Range) {
    if (!std::isfinite(o.start) || !(o.end > o.start))
      throw ParameterError("window", "a finite start below the end", fmt::format("[{}, {}]", o.start, o.end));
    res.mode = "range";
    res.start = o.start;
    res.end = o.end;
    const auto it = series.find("strain");
    if (!std::isfinite(res.end) && it != series.end() && !it->second.empty()) res.end = std::max(it->second.back(), res.start);
    res.message = fmt::format("configured strain range [{}, {}]", res.start, res.end);
    return res;
  }

  if (!(o.tolerance > 0.0)) throw ParameterError("window-tolerance", "> 0", fmt::format("{}", o.tolerance));
  if (o.minSamples < 6) throw ParameterError("window-min-samples", ">= 6", std::to_string(o.minSamples));
  checkColumns(series);
  res.mode = "detect";
  const auto& strain = series.at("strain");
  std::vector<std::size_t> idx;  // shear-stage samples
  const auto st = series.find("stage");
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (st == series.end() || st->second[i] == 2.0) idx.push_back(i);
  if (idx.empty()) throw InputError("steady window: the time series has no shear-stage samples");
  std::vector<const std::vector<double>*> obs;
  std::vector<std::string> names;
  for (const char* name : {"S2", "eta_deg", "phi"}) {
    const auto it = series.find(name);
    if (it != series.end()) {
      obs.push_back(&it->second);
      names.push_back(name);
    }
  }
  if (obs.empty()) throw InputError("steady window: the time series has none of the columns S2, eta_deg, phi");

  res.start = strain[idx.front()];
  res.end = strain[idx.back()];
  std::string why = "too few samples";
  for (int pct = 0; pct <= 80; pct += 5) {
    const std::size_t s0 = idx.size() * static_cast<std::size_t>(pct) / 100;
    const std::size_t n = idx.size() - s0;
    if (n < o.minSamples) break;
    const std::size_t third = n / 3;
    bool pass = true;
    for (std::size_t k = 0; k < obs.size() && pass; ++k) {
      std::vector<double> a, b;
      for (std::size_t j = 0; j < third; ++j) a.push_back((*obs[k])[idx[s0 + j]]);
      for (std::size_t j = n - third; j < n; ++j) b.push_back((*obs[k])[idx[s0 + j]]);
      const auto ra = stats::BlockAverage::compute(a), rb = stats::BlockAverage::compute(b);
      const double se = std::sqrt(ra.error * ra.error + rb.error * rb.error);
      const double diff = std::abs(ra.mean - rb.mean);
      if (!(diff <= o.tolerance * se)) {
        pass = false;
        why = fmt::format("{} drifts (|Δ| = {:.3g}, {:.3g} standard errors, from strain {:.4g})", names[k], diff,
                          se > 0.0 ? diff / se : INFINITY, strain[idx[s0]]);
      }
    }
    if (pass) {
      res.detected = true;
      res.start = strain[idx[s0]];
      res.message = fmt::format("plateau of {} detected from strain {:.6g} ({} samples)", fmt::join(names, ", "),
                                res.start, n);
      return res;
    }
  }
  res.message = "no plateau detected (" + why + "); using the whole shear stage";
  return res;
}

std::pair<std::size_t, std::size_t> SteadyWindow::frameRange(const std::vector<double>& strain,
                                                             const SteadyWindowResult& w) {
  std::size_t first = strain.size(), last = 0;
  const double tol = 1e-9 * std::max(1.0, std::abs(w.end));
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (strain[i] >= w.start - tol && strain[i] <= w.end + tol) {
      first = std::min(first, i);
      last = i + 1;
    }
  if (first >= last)
    throw InputError(fmt::format("statistics window: no snapshot in the strain range [{}, {}] (snapshots {})",
                                 w.start, w.end,
                                 strain.empty() ? std::string("none")
                                                : fmt::format("from {} to {}", strain.front(), strain.back())));
  return {first, last};
}

}  // namespace granlc::dem

#include "cli/histogram/HistogramRepair.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/Error.hpp"

namespace granlc::cli::histogram {

namespace {

void checkValues(const std::vector<HistogramPoint>& points, const std::string& path) {
  for (const HistogramPoint& p : points) {
    if (!std::isfinite(p.angle_deg) || p.angle_deg < -90.0 || p.angle_deg > 90.0)
      throw InputError(fmt::format("{}:{}: angle {} deg outside [-90, 90]", path, p.line, p.angle_deg));
    if (!std::isfinite(p.density))
      throw InputError(fmt::format("{}:{}: density {} is not a finite number", path, p.line, p.density));
  }
}

// Rows minus the longest non-decreasing subsequence of angles (patience sorting).
std::size_t outOfOrder(const std::vector<HistogramPoint>& points) {
  std::vector<double> tails;
  for (const HistogramPoint& p : points) {
    const auto it = std::upper_bound(tails.begin(), tails.end(), p.angle_deg);
    if (it == tails.end()) tails.push_back(p.angle_deg);
    else *it = p.angle_deg;
  }
  return points.size() - tails.size();
}

// Sorted input; equal angles are in file order. Returns the number of rows dropped.
std::size_t mergeDuplicates(std::vector<HistogramPoint>& points, const std::string& path) {
  std::vector<HistogramPoint> kept;
  for (const HistogramPoint& p : points) {
    if (kept.empty() || kept.back().angle_deg != p.angle_deg) {
      kept.push_back(p);
      continue;
    }
    if (kept.back().density != p.density)
      throw InputError(fmt::format("{}:{}: angle {} deg appears twice with different densities ({} here, {} on line "
                                   "{}); give one density per bin",
                                   path, p.line, p.angle_deg, p.density, kept.back().density, kept.back().line));
  }
  const std::size_t dropped = points.size() - kept.size();
  points = std::move(kept);
  return dropped;
}

// The negative density beyond the tolerance that comes first in the file, if any.
void refuseLargeNegatives(const std::vector<HistogramPoint>& points, double tol, double peak, const std::string& path) {
  const HistogramPoint* first = nullptr;
  for (const HistogramPoint& p : points)
    if (-p.density > tol * peak && (first == nullptr || p.line < first->line)) first = &p;
  if (first != nullptr)
    throw InputError(fmt::format("{}:{}: density {} is negative beyond the clip tolerance (|d| > clip-tol {} x peak "
                                 "density {:.6g} = {:.6g})",
                                 path, first->line, first->density, tol, peak, tol * peak));
}

// Sets the (tolerated) negative densities to 0 and records them.
void clipNegatives(AngleHistogram& h, const std::vector<HistogramPoint>& points, HistogramRepairs& r) {
  const std::vector<double> w = h.widths_deg();
  double moved = 0.0, total = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].density < 0.0) {
      ++r.clipped;
      moved += -points[i].density * w[i];
      if (points[i].density < r.largest_clipped) {
        r.largest_clipped = points[i].density;
        r.largest_clipped_line = points[i].line;
      }
      h.density[i] = 0.0;
    }
    total += h.density[i] * w[i];
  }
  r.clipped_mass_fraction = moved / total;
}

}  // namespace

AngleHistogram repairHistogram(std::vector<HistogramPoint> points, double clip_tol, const std::string& path,
                               HistogramRepairs& r) {
  r = HistogramRepairs{};
  r.clip_tol = clip_tol;
  r.rows = points.size();
  checkValues(points, path);
  r.reordered = outOfOrder(points);
  std::stable_sort(points.begin(), points.end(),
                   [](const HistogramPoint& a, const HistogramPoint& b) { return a.angle_deg < b.angle_deg; });
  r.merged = mergeDuplicates(points, path);
  if (points.size() < kMinHistogramBins)
    throw InputError(fmt::format("{}: needs at least {} rows (angle_deg, density) with distinct angles, got {}", path,
                                 kMinHistogramBins, points.size()));
  for (const HistogramPoint& p : points) r.peak = std::max(r.peak, p.density);
  if (!(r.peak > 0.0)) throw InputError(path + ": no density is positive (every density is zero or negative)");
  refuseLargeNegatives(points, clip_tol, r.peak, path);
  AngleHistogram h;
  for (const HistogramPoint& p : points) {
    h.centres_deg.push_back(p.angle_deg);
    h.density.push_back(p.density);
  }
  h.edges_deg = edgesFromCentres(h.centres_deg);
  clipNegatives(h, points, r);
  return h;
}

std::string HistogramRepairs::warning(const std::string& path) const {
  std::vector<std::string> parts;
  if (reordered > 0) parts.push_back(fmt::format("{} of {} rows out of angle order (sorted by angle)", reordered, rows));
  if (merged > 0) parts.push_back(fmt::format("{} exact duplicate rows merged", merged));
  if (clipped > 0)
    parts.push_back(fmt::format("{} negative densities clipped to 0 (the largest {:.6g} on line {}, {:.3g} % of the peak "
                                "density {:.6g}; clip-tol {}), moving {:.3g} % of the probability mass",
                                clipped, largest_clipped, largest_clipped_line, -100.0 * largest_clipped / peak, peak,
                                clip_tol, 100.0 * clipped_mass_fraction));
  return fmt::format("{}: histogram repaired: {}", path, fmt::join(parts, "; "));
}

}  // namespace granlc::cli::histogram

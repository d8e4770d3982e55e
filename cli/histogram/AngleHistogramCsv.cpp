#include "cli/histogram/AngleHistogramCsv.hpp"

#include <fmt/format.h>

#include "cli/histogram/CsvFields.hpp"
#include "core/Error.hpp"

namespace granlc::cli::histogram {

namespace {

// The rows of the file as read (no value checks: repairHistogram makes them).
std::vector<HistogramPoint> readRows(const std::string& path) {
  std::vector<HistogramPoint> rows;
  bool first = true;
  for (const CsvLine& l : readCsvLines(path, "histogram")) {
    const auto& f = l.fields;
    if (f.size() != 2)
      throw InputError(fmt::format("{}:{}: expected 2 columns (angle_deg, density), got {}", path, l.number, f.size()));
    HistogramPoint p;
    p.line = l.number;
    const bool na = parseNumber(f[0], p.angle_deg), nd = parseNumber(f[1], p.density);
    const bool header = first && !na && !nd;
    first = false;
    if (header) continue;
    if (!na) throw InputError(fmt::format("{}:{}: '{}' is not a number (angle in degrees)", path, l.number, f[0]));
    if (!nd) throw InputError(fmt::format("{}:{}: '{}' is not a number (density)", path, l.number, f[1]));
    rows.push_back(p);
  }
  return rows;
}

}  // namespace

AngleHistogram readAngleHistogramCsv(const std::string& path, double clip_tol, HistogramRepairs& repairs) {
  return repairHistogram(readRows(path), clip_tol, path, repairs);
}

}  // namespace granlc::cli::histogram

#pragma once
// FigureSize: --width, --height (inches) and --dpi of the commands that draw.
// Default width 3.4 in: one column of the paper; fonts are 8 pt (scripts/plot/style.py), so
// labels stay readable when the figure is printed at that width. height 0 = the kind's own
// default (2.6 in for one panel; transients 4.2 in, biaxiality 2.2 in). PNG pixels are
// round(width·dpi) × round(height·dpi).
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::cli::plot {

struct FigureSize {
  double width = 3.4;
  double height = 0.0;
  int dpi = 300;

  void describe(ParameterSet& ps) {
    ps.add("width", width, "in", "figure width (3.4 in = one paper column)", Range::closed(1.0, 20.0));
    ps.add("height", height, "in", "figure height (0 = the figure's default; else >= 1)", Range::closed(0.0, 20.0));
    ps.add("dpi", dpi, "1", "resolution of PNG output, pixels per inch", Range::closed(30.0, 1200.0));
  }
  // The job's size, after the check the range cannot say: a height is 0 or at least 1 in (a
  // smaller one leaves no room for the axes and matplotlib fails).
  void addTo(nlohmann::json& job) const {
    if (height != 0.0 && height < 1.0)
      throw ParameterError("height", "0 (the figure's default) or in [1, 20]", fmt::format("{}", height));
    job["width"] = width;
    job["height"] = height;
    job["dpi"] = dpi;
  }
};

}  // namespace granlc::cli::plot

#pragma once
// MapAxis: one axis of a `granlc map` grid from its text, "lo:hi:n" or a list "v1,v2,...".
//   lo:hi:n   n ≥ 2 points from lo to hi inclusive, equally spaced in the value (linear) or
//             in its logarithm (logarithmic; lo > 0); n = 1 is lo alone (lo = hi required);
//   v1,v2,... the values as given, which must be strictly increasing.
// Errors (granlc::ParameterError naming the parameter): an empty text, a malformed number,
// hi < lo (a reversed range), n < 1, a list that is not strictly increasing, non-finite
// values, a non-positive lo on a logarithmic axis, more than kMaxAxisPoints points.
#include <string>
#include <vector>

namespace granlc::map {

enum class Spacing { Linear, Logarithmic };

constexpr int kMaxAxisPoints = 10000;  // points per axis (a 10⁴ × 10⁴ map is far beyond any use)

std::vector<double> parseAxis(const std::string& text, Spacing spacing, const std::string& parameter);

}  // namespace granlc::map

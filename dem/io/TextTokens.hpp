#pragma once
// Whitespace tokenising and locale-free number parsing for the trajectory readers
// (dem/io/LammpsDumpReader.hpp, dem/io/MercuryDataReader.hpp).
#include <charconv>
#include <cstdint>
#include <string_view>
#include <vector>

namespace granlc::dem::text {

inline void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
}

// The whole token as a number (false otherwise; "nan" and "inf" parse, and are checked
// by the caller).
inline bool toDouble(std::string_view t, double& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

inline bool toInt(std::string_view t, std::int64_t& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc() && r.ptr == t.data() + t.size()) return true;
  double d = 0.0;  // "1e+06" and "1000.0" as LAMMPS may print large counts
  if (!toDouble(t, d) || d != static_cast<double>(static_cast<std::int64_t>(d))) return false;
  v = static_cast<std::int64_t>(d);
  return true;
}

inline bool blank(std::string_view s) { return s.find_first_not_of(" \t") == std::string_view::npos; }

}  // namespace granlc::dem::text

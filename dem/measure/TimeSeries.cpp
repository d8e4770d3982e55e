#include "dem/measure/TimeSeries.hpp"

#include <stdexcept>

#include "core/Error.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"

namespace granlc::dem {

const std::array<const char*, TimeSeries::kColumns>& TimeSeries::names() {
  static const std::array<const char*, kColumns> n = {
      "strain", "time", "stage", "phi", "Lx", "Ly", "Lz", "Pyy", "Pxx", "Pzz", "sigma_xy", "mu_eff",
      "coordination", "contacts", "sliding_fraction", "ke_trans", "ke_rot", "max_overlap",
      "neighbor_builds", "newton_failures", "S2", "eta_deg", "r"};
  return n;
}

std::size_t TimeSeries::column(const std::string& name) {
  const auto& n = names();
  for (std::size_t c = 0; c < kColumns; ++c)
    if (name == n[c]) return c;
  throw std::out_of_range("no time-series column '" + name + "'");
}

void TimeSeries::append(const Row& row) {
  for (std::size_t c = 0; c < kColumns; ++c) data_[c].push_back(row[c]);
}

std::map<std::string, std::vector<double>> TimeSeries::columns() const {
  std::map<std::string, std::vector<double>> m;
  for (std::size_t c = 0; c < kColumns; ++c) m[names()[c]] = data_[c];
  return m;
}

void TimeSeries::write(io::H5Output& out, const std::string& group) const {
  for (std::size_t c = 0; c < kColumns; ++c) out.write(group + "/" + names()[c], data_[c]);
}

TimeSeries TimeSeries::read(const io::H5Input& in, const std::string& group) {
  TimeSeries ts;
  for (std::size_t c = 0; c < kColumns; ++c) {
    ts.data_[c] = in.readDoubles(group + "/" + names()[c]);
    if (ts.data_[c].size() != ts.data_[0].size())
      throw InputError(in.path() + ": time-series columns of different lengths in " + group);
  }
  return ts;
}

}  // namespace granlc::dem

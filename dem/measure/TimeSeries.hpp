#pragma once
// The scalar time series of a `granlc dem` run (docs/dem.md "Output layout", /timeseries):
// one entry per sample, every column the same length. The column names are fixed here, in
// the documented order; values are appended one sample (Row) at a time.
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace granlc::io {
class H5Output;
class H5Input;
}

namespace granlc::dem {

class TimeSeries {
 public:
  static constexpr std::size_t kColumns = 23;
  static const std::array<const char*, kColumns>& names();
  using Row = std::array<double, kColumns>;
  // Index of a column by name (std::out_of_range if unknown).
  static std::size_t column(const std::string& name);

  void append(const Row& row);
  std::size_t size() const { return data_[0].size(); }
  const std::vector<double>& operator[](const std::string& name) const { return data_[column(name)]; }
  const std::vector<double>& at(std::size_t c) const { return data_[c]; }

  // As named columns (the input of dem/measure/DemMeasurement).
  std::map<std::string, std::vector<double>> columns() const;
  // Every column as /<group>/<name>.
  void write(io::H5Output& out, const std::string& group) const;
  // Read back what write() wrote (InputError if a column is missing or lengths differ).
  static TimeSeries read(const io::H5Input& in, const std::string& group);

 private:
  std::array<std::vector<double>, kColumns> data_;
};

}  // namespace granlc::dem

#pragma once
// DictSink: the H5Output writing interface (io/H5Output.hpp: write(name, data),
// attribute(object, key, value)) filling nested Python dictionaries instead of an HDF5 file,
// in the layout granlc.load() gives a file (docs/python.md "load"): a group is a dict, a
// dataset a numpy array (a scalar dataset a Python number), the attributes of a group are
// the dict under its "attrs" key.
#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace granlc::python {

class DictSink {
 public:
  void write(const std::string& name, const std::vector<double>& data, const std::vector<std::size_t>& dims = {});
  void write(const std::string& name, double scalar);
  void write(const std::string& name, std::int64_t scalar);
  void attribute(const std::string& object, const std::string& key, double v);
  void attribute(const std::string& object, const std::string& key, std::int64_t v);
  void attribute(const std::string& object, const std::string& key, const std::string& v);
  void attribute(const std::string& object, const std::string& key, const std::vector<double>& v);

  const pybind11::dict& root() const { return root_; }

 private:
  // The dict of group `path` ("/a/b", created on demand) and, for a dataset, its leaf name.
  pybind11::dict group(const std::string& path);
  pybind11::dict parentOf(const std::string& name, std::string& leaf);
  void setAttribute(const std::string& object, const std::string& key, pybind11::object value);
  pybind11::dict root_;
};

}  // namespace granlc::python

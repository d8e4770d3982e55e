// DictSink (python/DictSink.hpp).
#include "python/DictSink.hpp"

#include <sstream>

#include <pybind11/numpy.h>

namespace py = pybind11;

namespace granlc::python {

namespace {

std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '/'))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

py::array_t<double> array(const std::vector<double>& data, const std::vector<std::size_t>& dims) {
  std::vector<py::ssize_t> shape;
  for (const std::size_t d : dims) shape.push_back(static_cast<py::ssize_t>(d));
  if (shape.empty()) shape.push_back(static_cast<py::ssize_t>(data.size()));
  py::array_t<double> a(shape);
  std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

}  // namespace

py::dict DictSink::group(const std::string& path) {
  py::dict d = root_;
  for (const std::string& part : components(path)) {
    if (!d.contains(part)) d[py::str(part)] = py::dict();
    d = d[py::str(part)].cast<py::dict>();
  }
  return d;
}

py::dict DictSink::parentOf(const std::string& name, std::string& leaf) {
  const std::size_t slash = name.find_last_of('/');
  leaf = slash == std::string::npos ? name : name.substr(slash + 1);
  return group(slash == std::string::npos ? std::string() : name.substr(0, slash));
}

void DictSink::write(const std::string& name, const std::vector<double>& data, const std::vector<std::size_t>& dims) {
  std::string leaf;
  parentOf(name, leaf)[py::str(leaf)] = array(data, dims);
}

void DictSink::write(const std::string& name, double scalar) {
  std::string leaf;
  parentOf(name, leaf)[py::str(leaf)] = py::float_(scalar);
}

void DictSink::write(const std::string& name, std::int64_t scalar) {
  std::string leaf;
  parentOf(name, leaf)[py::str(leaf)] = py::int_(scalar);
}

void DictSink::setAttribute(const std::string& object, const std::string& key, py::object value) {
  py::dict g = group(object);
  if (!g.contains("attrs")) g["attrs"] = py::dict();
  g["attrs"].cast<py::dict>()[py::str(key)] = std::move(value);
}

void DictSink::attribute(const std::string& object, const std::string& key, double v) {
  setAttribute(object, key, py::float_(v));
}

void DictSink::attribute(const std::string& object, const std::string& key, std::int64_t v) {
  setAttribute(object, key, py::int_(v));
}

void DictSink::attribute(const std::string& object, const std::string& key, const std::string& v) {
  setAttribute(object, key, py::str(v));
}

void DictSink::attribute(const std::string& object, const std::string& key, const std::vector<double>& v) {
  setAttribute(object, key, array(v, {}));
}

}  // namespace granlc::python

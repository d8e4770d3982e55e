// Implementation of io/H5Output.hpp with the HDF5 C API.
#include "io/H5Output.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <variant>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "core/Version.hpp"
#include "io/H5Error.hpp"
#include "io/H5Handle.hpp"
#include "io/H5Path.hpp"
#include "io/OutputPath.hpp"

namespace granlc::io {

namespace fs = std::filesystem;

namespace {

// HDF5's own message for a failed open/create is long; keep the OS part if present.
std::string shortReason(const std::string& detail) {
  const std::string key = "error message = '";
  const auto at = detail.find(key);
  if (at == std::string::npos) return detail;
  const auto end = detail.find('\'', at + key.size());
  return detail.substr(at + key.size(), end == std::string::npos ? std::string::npos
                                                                 : end - at - key.size());
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

H5Handle utf8StringType() {
  H5Handle t(checkId(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  checkStatus(H5Tset_size(t.get(), H5T_VARIABLE), "H5Tset_size");
  checkStatus(H5Tset_cset(t.get(), H5T_CSET_UTF8), "H5Tset_cset");
  return t;
}

// A dataspace for `count` values laid out as `dims` (empty dims: 1-D of length count).
H5Handle simpleSpace(std::size_t count, const std::vector<std::size_t>& dims,
                     const std::string& name) {
  std::vector<hsize_t> hd;
  if (dims.empty()) {
    hd.push_back(count);
  } else {
    const std::size_t product =
        std::accumulate(dims.begin(), dims.end(), std::size_t{1}, std::multiplies<>());
    if (product != count)
      throw std::invalid_argument("H5Output: dataset '" + name + "' has " +
                                  std::to_string(count) + " values but dims give " +
                                  std::to_string(product));
    hd.assign(dims.begin(), dims.end());
  }
  return H5Handle(checkId(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr),
                          "H5Screate_simple for '" + name + "'"));
}

}  // namespace

struct H5Output::Impl {
  std::string role;  // the parameter naming the file in messages ("out", "checkpoint")
  std::string tmp;
  H5Handle file;
  bool committed = false;

  void requireOpen(const std::string& what) const {
    if (!file.valid())
      throw std::logic_error("H5Output: " + what + " after commit() or on a closed file");
  }

  bool linkExists(const std::string& path) const {
    const htri_t e = H5Lexists(file.get(), path.c_str(), H5P_DEFAULT);
    checkStatus(static_cast<herr_t>(e < 0 ? -1 : 0), "H5Lexists('" + path + "')");
    return e > 0;
  }

  // Open the group `parts` (the first n components), creating missing groups on the way.
  H5Handle group(const std::vector<std::string>& parts, std::size_t n) const {
    H5Handle g(checkId(H5Gopen2(file.get(), "/", H5P_DEFAULT), "H5Gopen2('/')"));
    for (std::size_t i = 0; i < n && i < parts.size(); ++i) {
      const std::string sub = joinH5Path(parts, i + 1);
      if (linkExists(sub)) {
        H5O_info_t info;
        checkStatus(H5Oget_info_by_name2(file.get(), sub.c_str(), &info, H5O_INFO_BASIC,
                                         H5P_DEFAULT),
                    "H5Oget_info('" + sub + "')");
        if (info.type != H5O_TYPE_GROUP)
          throw std::runtime_error("H5Output: '" + sub + "' exists and is not a group");
        g = H5Handle(checkId(H5Gopen2(file.get(), sub.c_str(), H5P_DEFAULT),
                             "H5Gopen2('" + sub + "')"));
      } else {
        H5Handle gcpl(checkId(H5Pcreate(H5P_GROUP_CREATE), "H5Pcreate(group)"));
        checkStatus(H5Pset_link_creation_order(gcpl.get(),
                                               H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                    "H5Pset_link_creation_order");
        checkStatus(H5Pset_attr_creation_order(gcpl.get(),
                                               H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                    "H5Pset_attr_creation_order");
        g = H5Handle(checkId(H5Gcreate2(file.get(), sub.c_str(), H5P_DEFAULT, gcpl.get(),
                                        H5P_DEFAULT),
                             "H5Gcreate2('" + sub + "')"));
      }
    }
    return g;
  }

  // The object an attribute goes on: an existing group or dataset, or a new group.
  H5Handle object(const std::string& objectPath) const {
    const auto parts = splitH5Path(objectPath);
    const std::string full = joinH5Path(parts);
    bool exists = true;  // H5Lexists fails on a missing intermediate group: check each level
    for (std::size_t i = 1; i <= parts.size() && exists; ++i)
      exists = linkExists(joinH5Path(parts, i));
    if (parts.empty() || !exists) return group(parts, parts.size());
    // Parents exist when the link does.
    return H5Handle(checkId(H5Oopen(file.get(), full.c_str(), H5P_DEFAULT),
                            "H5Oopen('" + full + "')"));
  }

  // Create dataset `name` (parents on demand) of type fileType over `space` and write buf.
  void dataset(const std::string& name, hid_t memType, hid_t fileType, hid_t space,
               const void* buf, bool empty) const {
    requireOpen("write('" + name + "')");
    const auto parts = splitH5Path(name);
    if (parts.empty()) throw std::invalid_argument("H5Output: dataset name is empty");
    const std::string full = joinH5Path(parts);
    const H5Handle parent = group(parts, parts.size() - 1);
    if (linkExists(full)) throw std::runtime_error("H5Output: '" + full + "' already exists");
    H5Handle d(checkId(H5Dcreate2(parent.get(), parts.back().c_str(), fileType, space,
                                  H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       "H5Dcreate2('" + full + "')"));
    if (!empty)
      checkStatus(H5Dwrite(d.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf),
                  "H5Dwrite('" + full + "')");
    checkStatus(d.reset(), "H5Dclose('" + full + "')");
  }

  template <class T>
  void array(const std::string& name, hid_t memType, hid_t fileType, const std::vector<T>& data,
             const std::vector<std::size_t>& dims) const {
    const H5Handle space = simpleSpace(data.size(), dims, name);
    dataset(name, memType, fileType, space.get(), data.data(), data.empty());
  }

  template <class T>
  void scalar(const std::string& name, hid_t memType, hid_t fileType, const T& value) const {
    const H5Handle space(checkId(H5Screate(H5S_SCALAR), "H5Screate(scalar)"));
    dataset(name, memType, fileType, space.get(), &value, false);
  }

  // Write attribute `key` (replacing an existing one) on `objectPath`.
  void attr(const std::string& objectPath, const std::string& key, hid_t memType,
            hid_t fileType, hid_t space, const void* buf, bool empty) const {
    requireOpen("attribute('" + objectPath + "', '" + key + "')");
    if (key.empty()) throw std::invalid_argument("H5Output: attribute name is empty");
    const H5Handle obj = object(objectPath);
    const htri_t exists = H5Aexists(obj.get(), key.c_str());
    checkStatus(static_cast<herr_t>(exists < 0 ? -1 : 0), "H5Aexists('" + key + "')");
    if (exists > 0) checkStatus(H5Adelete(obj.get(), key.c_str()), "H5Adelete('" + key + "')");
    H5Handle a(checkId(H5Acreate2(obj.get(), key.c_str(), fileType, space, H5P_DEFAULT,
                                  H5P_DEFAULT),
                       "H5Acreate2('" + objectPath + "', '" + key + "')"));
    if (!empty)
      checkStatus(H5Awrite(a.get(), memType, buf),
                  "H5Awrite('" + objectPath + "', '" + key + "')");
    checkStatus(a.reset(), "H5Aclose('" + key + "')");
  }
};

H5Output::H5Output(std::string path, const std::string& what)
    : impl_(std::make_unique<Impl>()), path_(std::move(path)) {
  silenceHdf5Errors();
  checkOutput(path_, what);
  removeStaleTemporaries(path_);
  impl_->role = what;
  impl_->tmp = temporaryName(path_);
  registerTemporary(impl_->tmp);

  H5Handle fapl(checkId(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate(file access)"));
  // Do not fail on file systems without locking support (NFS, some containers).
  checkStatus(H5Pset_file_locking(fapl.get(), false, true), "H5Pset_file_locking");
  // The root group lists its links and attributes in creation order, like the others.
  H5Handle fcpl(checkId(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate(file create)"));
  checkStatus(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
              "H5Pset_link_creation_order");
  checkStatus(H5Pset_attr_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
              "H5Pset_attr_creation_order");
  const hid_t f = H5Fcreate(impl_->tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (f < 0) {
    const std::string reason = shortReason(hdf5ErrorDetail());
    std::error_code ec;
    fs::remove(impl_->tmp, ec);
    unregisterTemporary(impl_->tmp);
    throw InputError("cannot create output file '" + path_ + "'" +
                     (reason.empty() ? std::string() : ": " + reason));
  }
  impl_->file = H5Handle(f);
}

H5Output::~H5Output() {
  if (!impl_) return;
  impl_->file.reset();
  if (!impl_->committed && !impl_->tmp.empty()) {
    std::error_code ec;
    fs::remove(impl_->tmp, ec);
    unregisterTemporary(impl_->tmp);
  }
}

void H5Output::write(const std::string& name, const std::vector<double>& data,
                     const std::vector<std::size_t>& dims) {
  impl_->array(name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, dims);
}

void H5Output::write(const std::string& name, const std::vector<float>& data,
                     const std::vector<std::size_t>& dims) {
  impl_->array(name, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, data, dims);
}

void H5Output::write(const std::string& name, const std::vector<std::int64_t>& data,
                     const std::vector<std::size_t>& dims) {
  impl_->array(name, H5T_NATIVE_INT64, H5T_STD_I64LE, data, dims);
}

void H5Output::write(const std::string& name, double scalar) {
  impl_->scalar(name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, scalar);
}

void H5Output::write(const std::string& name, std::int64_t scalar) {
  impl_->scalar(name, H5T_NATIVE_INT64, H5T_STD_I64LE, scalar);
}

void H5Output::writeString(const std::string& name, const std::string& text) {
  const H5Handle type = utf8StringType();
  const char* ptr = text.c_str();
  const H5Handle space(checkId(H5Screate(H5S_SCALAR), "H5Screate(scalar)"));
  impl_->dataset(name, type.get(), type.get(), space.get(), &ptr, false);
}

void H5Output::attribute(const std::string& object, const std::string& key, double v) {
  const H5Handle space(checkId(H5Screate(H5S_SCALAR), "H5Screate(scalar)"));
  impl_->attr(object, key, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, space.get(), &v, false);
}

void H5Output::attribute(const std::string& object, const std::string& key, std::int64_t v) {
  const H5Handle space(checkId(H5Screate(H5S_SCALAR), "H5Screate(scalar)"));
  impl_->attr(object, key, H5T_NATIVE_INT64, H5T_STD_I64LE, space.get(), &v, false);
}

void H5Output::attribute(const std::string& object, const std::string& key,
                         const std::string& v) {
  const H5Handle type = utf8StringType();
  const char* ptr = v.c_str();
  const H5Handle space(checkId(H5Screate(H5S_SCALAR), "H5Screate(scalar)"));
  impl_->attr(object, key, type.get(), type.get(), space.get(), &ptr, false);
}

void H5Output::attribute(const std::string& object, const std::string& key,
                         const std::vector<double>& v) {
  // An empty list is stored with a null dataspace (zero-sized simple spaces are not
  // portable for attributes).
  const H5Handle space = v.empty()
                             ? H5Handle(checkId(H5Screate(H5S_NULL), "H5Screate(null)"))
                             : simpleSpace(v.size(), {}, object + "@" + key);
  impl_->attr(object, key, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, space.get(), v.data(), v.empty());
}

void H5Output::writeConfig(const ParameterSet& params) {
  const std::string group = "/config";
  for (const Parameter& p : params.all()) {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, bool>) {
            attribute(group, p.key, std::int64_t{*target ? 1 : 0});
          } else if constexpr (std::is_same_v<T, int>) {
            attribute(group, p.key, static_cast<std::int64_t>(*target));
          } else {
            attribute(group, p.key, *target);
          }
        },
        p.target);
  }
  attribute(group, "command", params.command());
  attribute(group, "granlc_version", std::string(kVersion));
  attribute(group, "config_toml", params.toToml());
  attribute(group, "created_utc", utcNow());
}

void H5Output::commit() {
  if (impl_->committed) throw std::logic_error("H5Output: commit() called twice");
  impl_->requireOpen("commit()");
  checkStatus(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "H5Fflush('" + impl_->tmp + "')");
  checkStatus(impl_->file.reset(), "H5Fclose('" + impl_->tmp + "')");
  // Again just before the rename: a special file may have appeared at path_ meanwhile.
  checkOutput(path_, impl_->role);
  std::error_code ec;
  fs::rename(impl_->tmp, path_, ec);
  if (ec)
    throw InputError("cannot rename '" + impl_->tmp + "' to '" + path_ + "': " + ec.message());
  unregisterTemporary(impl_->tmp);
  impl_->committed = true;
}

}  // namespace granlc::io

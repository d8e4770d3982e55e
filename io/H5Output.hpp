#pragma once
// H5Output: an HDF5 result file written atomically.
//
// The file is created under a temporary name (`<path>.tmp.<pid>`) and renamed to `path`
// only by commit(); if the object is destroyed without commit() (an exception, a failed
// run) the temporary file is removed, so no half-written result is ever left behind. The
// path obeys the output-path policy of io/OutputPath.hpp (no special files, no links; the
// temporary is removed on SIGINT/SIGTERM, and stale ones of dead processes are cleared).
// Every HDF5 call's status is checked; failures throw:
// granlc::InputError for "cannot create/rename file" (user-fixable), std::runtime_error otherwise.
//
// Layout conventions used by every command:
//   /config        group; one attribute per configuration parameter (typed), plus
//                  "command", "granlc_version", "config_toml" (the whole configuration as
//                  TOML text, re-runnable with --config), "created_utc".
//   /<group>/...   datasets; groups are created on demand from the slash-separated name.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace granlc {
class ParameterSet;
}

namespace granlc::io {

class H5Output {
 public:
  // Creates the temporary file after io::checkOutput(path, what) (io/OutputPath.hpp); `what`
  // names the file in messages ("out", "checkpoint").
  explicit H5Output(std::string path, const std::string& what = "out");
  ~H5Output();                          // removes the temporary file unless committed
  H5Output(const H5Output&) = delete;
  H5Output& operator=(const H5Output&) = delete;

  const std::string& path() const { return path_; }

  // Datasets. `name` may contain '/', intermediate groups are created. dims empty = 1-D.
  void write(const std::string& name, const std::vector<double>& data,
             const std::vector<std::size_t>& dims = {});
  void write(const std::string& name, const std::vector<float>& data,
             const std::vector<std::size_t>& dims = {});
  void write(const std::string& name, const std::vector<std::int64_t>& data,
             const std::vector<std::size_t>& dims = {});
  void write(const std::string& name, double scalar);
  void write(const std::string& name, std::int64_t scalar);
  void writeString(const std::string& name, const std::string& text);

  // Attributes on a group or dataset (`object` path, "/" for the root; created if a group).
  void attribute(const std::string& object, const std::string& key, double v);
  void attribute(const std::string& object, const std::string& key, std::int64_t v);
  void attribute(const std::string& object, const std::string& key, const std::string& v);
  void attribute(const std::string& object, const std::string& key, const std::vector<double>& v);

  // The complete configuration as attributes of /config (see layout above).
  void writeConfig(const ParameterSet& params);

  // Close and rename to path(). After commit() no further writes are allowed.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace granlc::io

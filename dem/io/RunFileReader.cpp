#include "dem/io/RunFileReader.hpp"

#include <fmt/format.h>

#include "core/Error.hpp"
#include "io/H5Input.hpp"

namespace granlc::dem {

void RunFileReader::requireDemRun(const io::H5Input& in) {
  if (in.isGroup("/config") && in.hasAttribute("/config", "command")) {
    const std::string cmd = in.attributeString("/config", "command");
    if (cmd != "dem" && cmd != "import")
      throw InputError(fmt::format("{}: not a granlc dem run (written by '{}')", in.path(), cmd));
  }
  if (!in.isGroup("/snapshots"))
    throw InputError(fmt::format("{}: not a granlc dem run (no /snapshots group)", in.path()));
}

RunIdentity RunFileReader::identity(const io::H5Input& in) {
  RunIdentity id;
  id.imported = in.hasAttribute("/config", "command") && in.attributeString("/config", "command") == "import";
  const std::string g = id.imported ? "/source" : "/config";
  if (id.imported && !in.isGroup("/source"))
    throw InputError(fmt::format("{}: an imported run without /source (the grains' description)", in.path()));
  if (in.hasAttribute(g, "shape")) id.shape = in.attributeString(g, "shape");
  if (in.hasAttribute(g, "mu")) id.mu = in.attributeDouble(g, "mu");
  if (in.hasAttribute(g, "alpha")) id.alpha = in.attributeDouble(g, "alpha");
  if (id.shape == "sphere") id.alpha = 1.0;  // dem's /config keeps the unused alpha default for spheres
  const char* dc = id.imported ? "diameter_convention" : "diameter-convention";
  if (in.hasAttribute(g, dc)) id.diameterConvention = in.attributeString(g, dc);
  if (in.hasAttribute("/config", "strain-stats")) id.strainStats = in.attributeDouble("/config", "strain-stats");
  if (in.hasAttribute("/config", "config_toml")) id.configToml = in.attributeString("/config", "config_toml");
  if (in.isDataset("/run/shear_rate")) id.shearRate = in.readDouble("/run/shear_rate");
  if (in.isDataset("/run/diameter")) id.diameter = in.readDouble("/run/diameter");
  return id;
}

SnapshotSeries RunFileReader::readSnapshots(const io::H5Input& in) {
  SnapshotSeries s;
  s.strain = in.readDoubles("/snapshots/strain");
  const std::size_t n = s.strain.size();
  auto read3 = [&](const std::string& name) {
    const auto dims = in.dims(name);
    if (dims.size() != 3 || dims[0] != n || dims[2] != 3)
      throw InputError(fmt::format("{}: {} must have shape ({}, N, 3), got {} dimensions", in.path(), name, n,
                                   dims.size()));
    if (s.grains == 0) s.grains = dims[1];
    if (dims[1] != s.grains)
      throw InputError(fmt::format("{}: {} has {} grains, the orientations {}", in.path(), name, dims[1], s.grains));
    const auto d = in.readDoubles(name);
    return std::vector<float>(d.begin(), d.end());
  };
  s.orientation = read3("/snapshots/orientation");
  s.omega = read3("/snapshots/omega");
  return s;
}

TimeSeriesColumns RunFileReader::readTimeSeries(const io::H5Input& in) {
  TimeSeriesColumns cols;
  if (!in.isGroup("/timeseries")) return cols;
  std::size_t len = 0;
  bool first = true;
  for (const auto& name : in.children("/timeseries")) {
    const std::string path = "/timeseries/" + name;
    if (!in.isDataset(path) || in.dims(path).size() != 1) continue;
    auto v = in.readDoubles(path);
    if (!first && v.size() != len)
      throw InputError(fmt::format("{}: {} has {} samples, the other time-series columns {}", in.path(), path,
                                   v.size(), len));
    len = v.size();
    first = false;
    cols.emplace(name, std::move(v));
  }
  if (!cols.empty() && !cols.count("strain"))
    throw InputError(fmt::format("{}: /timeseries has no 'strain' column", in.path()));
  return cols;
}

RunFile RunFileReader::read(const std::string& path) {
  const io::H5Input in(path);
  requireDemRun(in);
  RunFile r;
  r.path = path;
  r.snapshots = readSnapshots(in);
  r.timeSeries = readTimeSeries(in);
  return r;
}

}  // namespace granlc::dem

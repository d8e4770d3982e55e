#include "dem/io/MercuryDataReader.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/io/TextLines.hpp"
#include "dem/io/TextTokens.hpp"

namespace granlc::dem {
namespace {

constexpr const char* kColumns[] = {"x",   "y",     "z",   "vx",     "vy",     "vz",     "radius",
                                    "roll", "pitch", "yaw", "omegax", "omegay", "omegaz", "species"};
constexpr std::size_t kBase = sizeof kColumns / sizeof kColumns[0];

struct Truncated {};

constexpr double kMaxGrains = 1e9;  // a larger count is a corrupt header

class DataParser {
 public:
  explicit DataParser(TextLines& in) : in_(in) {}

  void header(const std::string& line, TrajectoryFrame& f) {
    if (!in_.terminated()) throw Truncated{};  // the file's last line, cut short
    text::split(line, tok_);
    if (tok_.size() == 6)
      fail("a 2D MercuryDPM data file (6 header values: N time xmin ymin xmax ymax); only 3D files can be imported");
    if (tok_.size() != 8) fail(fmt::format("snapshot header has {} values, expected 8 (N time xmin ymin zmin xmax ymax zmax)", tok_.size()));
    double v[8];
    for (std::size_t k = 0; k < 8; ++k)
      if (!text::toDouble(tok_[k], v[k]) || !std::isfinite(v[k])) fail(fmt::format("header value '{}' is not a finite number", tok_[k]));
    if (!(v[0] >= 0 && v[0] <= kMaxGrains) || v[0] != std::floor(v[0]))
      fail(fmt::format("particle count '{}' is not an integer in [0, {}]", tok_[0], kMaxGrains));
    f.atoms = static_cast<std::size_t>(v[0]);
    f.time = v[1];
    for (int d = 0; d < 3; ++d) {
      f.box.lo[d] = v[2 + d];
      f.box.hi[d] = v[5 + d];
      if (!(f.box.hi[d] > f.box.lo[d])) fail(fmt::format("domain has a non-positive length along axis {}", "xyz"[d]));
    }
  }

  void rows(TrajectoryFrame& f) {
    std::string line;
    std::size_t nc = 0;
    for (std::size_t i = 0; i < f.atoms; ++i) {
      if (!in_.next(line) || !in_.terminated()) throw Truncated{};
      text::split(line, tok_);
      if (i == 0) {
        f.firstAtomLine = in_.lineNumber();
        nc = tok_.size();
        if (nc < kBase) fail(fmt::format("particle row has {} values, expected at least {} ({})", nc, kBase, "x y z vx vy vz radius roll pitch yaw omegax omegay omegaz species"));
        f.columns.assign(std::begin(kColumns), std::end(kColumns));
        for (std::size_t k = kBase; k < nc; ++k) f.columns.push_back(fmt::format("extra{}", k - kBase + 1));
        f.values.reserve(std::min<std::size_t>(f.atoms, 1u << 16) * nc);  // grows with the rows actually read
      }
      if (tok_.size() != nc) fail(fmt::format("particle row has {} values, the snapshot's first row {}", tok_.size(), nc));
      for (std::size_t k = 0; k < nc; ++k) {
        double v = 0.0;
        if (!text::toDouble(tok_[k], v)) fail(fmt::format("particle row has a value that is not a number: '{}'", tok_[k]));
        f.values.push_back(v);
      }
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", in_.path(), in_.lineNumber(), what));
  }

 private:
  TextLines& in_;
  std::vector<std::string_view> tok_;
};

}  // namespace

TrajectoryReadReport MercuryDataReader::read(const std::string& path, const FrameSink& sink, std::int64_t firstStep) {
  TextLines in(path);
  DataParser parser(in);
  TrajectoryReadReport report;
  std::string line;
  while (in.next(line)) {
    if (text::blank(line)) continue;
    TrajectoryFrame f;
    f.file = path;
    f.line = in.lineNumber();
    f.step = firstStep + static_cast<std::int64_t>(report.frames);
    try {
      parser.header(line, f);
      parser.rows(f);
    } catch (const Truncated&) {
      report.truncated = fmt::format("{}: the snapshot starting at line {} is incomplete (the file ends at line {}); "
                                     "imported up to snapshot {}",
                                     path, f.line, in.lineNumber(), report.frames);
      break;
    }
    sink(std::move(f));
    ++report.frames;
  }
  return report;
}

}  // namespace granlc::dem

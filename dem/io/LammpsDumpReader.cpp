#include "dem/io/LammpsDumpReader.hpp"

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

struct Truncated {};  // the end of the file inside a snapshot

constexpr std::int64_t kMaxGrains = 1'000'000'000;  // a larger count is a corrupt header

class FrameParser {
 public:
  explicit FrameParser(TextLines& in) : in_(in) {}

  // Parses the snapshot whose first line is `line`; leaves the line after it in `line`
  // (returns false when the file ends after the snapshot).
  bool parse(std::string& line, TrajectoryFrame& f) {
    bool step = false, atoms = false, box = false;
    if (!in_.terminated()) throw Truncated{};
    for (;;) {
      const std::string_view item = header(line);
      if (item == "TIMESTEP") {
        f.step = integer(nextLine(line), "timestep");
        step = true;
      } else if (item == "TIME") {
        f.time = number(nextLine(line), "time");
      } else if (item == "UNITS") {
        nextLine(line);
      } else if (item == "NUMBER OF ATOMS") {
        const std::int64_t n = integer(nextLine(line), "number of atoms");
        if (n < 0 || n > kMaxGrains) fail(fmt::format("number of atoms {} is not in [0, {}]", n, kMaxGrains));
        f.atoms = static_cast<std::size_t>(n);
        atoms = true;
      } else if (item.substr(0, 10) == "BOX BOUNDS") {
        readBox(item, line, f.box);
        box = true;
      } else if (item.substr(0, 5) == "ATOMS") {
        if (!step || !atoms || !box)
          fail(fmt::format("snapshot starting at line {} has no ITEM: {} before ITEM: ATOMS", f.line,
                           !step ? "TIMESTEP" : !atoms ? "NUMBER OF ATOMS" : "BOX BOUNDS"));
        readAtoms(item.substr(5), line, f);
        return skipBlank(line);
      } else {
        fail(fmt::format("unknown dump item 'ITEM: {}'", item));
      }
      nextLine(line);
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", in_.path(), in_.lineNumber(), what));
  }

 private:
  std::string_view header(const std::string& line) const {
    std::string_view s(line);
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos || s.substr(b, 5) != "ITEM:")
      fail(fmt::format("expected an 'ITEM:' line, found '{}'", line.substr(0, 60)));
    s.remove_prefix(b + 5);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  }

  // The next line; the end of the file, or a last line cut short, inside a snapshot is a truncation.
  const std::string& nextLine(std::string& line) {
    if (!in_.next(line) || !in_.terminated()) throw Truncated{};
    return line;
  }

  bool skipBlank(std::string& line) {
    while (in_.next(line))
      if (!text::blank(line)) return true;
    return false;
  }

  std::int64_t integer(const std::string& line, const char* what) {
    text::split(line, tok_);
    std::int64_t v = 0;
    if (tok_.size() != 1 || !text::toInt(tok_[0], v)) fail(fmt::format("{} '{}' is not an integer", what, line));
    return v;
  }

  double number(const std::string& line, const char* what) {
    text::split(line, tok_);
    double v = 0;
    if (tok_.size() != 1 || !text::toDouble(tok_[0], v) || !std::isfinite(v))
      fail(fmt::format("{} '{}' is not a finite number", what, line));
    return v;
  }

  void readBox(std::string_view item, std::string& line, TrajectoryBox& b) {
    b.triclinic = item.find("xy") != std::string_view::npos;
    double bound[3][3] = {};
    for (int d = 0; d < 3; ++d) {
      text::split(nextLine(line), tok_);
      const std::size_t want = b.triclinic ? 3 : 2;
      if (tok_.size() != want) fail(fmt::format("box line has {} numbers, expected {}", tok_.size(), want));
      for (std::size_t k = 0; k < want; ++k)
        if (!text::toDouble(tok_[k], bound[d][k]) || !std::isfinite(bound[d][k]))
          fail(fmt::format("box bound '{}' is not a finite number", tok_[k]));
    }
    b.xy = bound[0][2];
    b.xz = bound[1][2];
    b.yz = bound[2][2];
    // the cell's bounds from LAMMPS's bounding box of a triclinic cell
    const double xmin = std::min({0.0, b.xy, b.xz, b.xy + b.xz}), xmax = std::max({0.0, b.xy, b.xz, b.xy + b.xz});
    b.lo[0] = bound[0][0] - xmin;
    b.hi[0] = bound[0][1] - xmax;
    b.lo[1] = bound[1][0] - std::min(0.0, b.yz);
    b.hi[1] = bound[1][1] - std::max(0.0, b.yz);
    b.lo[2] = bound[2][0];
    b.hi[2] = bound[2][1];
    for (int d = 0; d < 3; ++d)
      if (!(b.hi[d] > b.lo[d])) fail(fmt::format("box has a non-positive length along axis {}", "xyz"[d]));
  }

  void readAtoms(std::string_view cols, std::string& line, TrajectoryFrame& f) {
    text::split(cols, tok_);
    if (tok_.empty()) fail("ITEM: ATOMS names no columns");
    f.columns.assign(tok_.begin(), tok_.end());
    const std::size_t nc = f.columns.size();
    f.values.clear();
    f.values.reserve(std::min<std::size_t>(f.atoms, 1u << 16) * nc);  // grows with the rows actually read
    for (std::size_t i = 0; i < f.atoms; ++i) {
      nextLine(line);
      if (i == 0) f.firstAtomLine = in_.lineNumber();
      text::split(line, tok_);
      if (tok_.size() != nc) fail(fmt::format("atom row has {} values, ITEM: ATOMS names {} columns", tok_.size(), nc));
      for (std::size_t k = 0; k < nc; ++k) {
        double v = 0.0;
        if (!text::toDouble(tok_[k], v)) fail(fmt::format("atom row has a value that is not a number: '{}'", tok_[k]));
        f.values.push_back(v);
      }
    }
  }

  TextLines& in_;
  std::vector<std::string_view> tok_;
};

}  // namespace

TrajectoryReadReport LammpsDumpReader::read(const std::string& path, const FrameSink& sink) {
  TextLines in(path);
  FrameParser parser(in);
  TrajectoryReadReport report;
  std::string line;
  bool more = in.next(line);
  while (more && text::blank(line)) more = in.next(line);
  std::int64_t lastStep = 0;
  while (more) {
    TrajectoryFrame f;
    f.file = path;
    f.line = in.lineNumber();
    try {
      more = parser.parse(line, f);
    } catch (const Truncated&) {
      report.truncated = fmt::format("{}: the snapshot starting at line {} is incomplete (the file ends at line {}); "
                                     "imported up to {}",
                                     path, f.line, in.lineNumber(),
                                     report.frames ? fmt::format("timestep {}", lastStep) : std::string("nothing"));
      break;
    }
    lastStep = f.step;
    sink(std::move(f));
    ++report.frames;
  }
  return report;
}

}  // namespace granlc::dem

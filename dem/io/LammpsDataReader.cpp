#include "dem/io/LammpsDataReader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {
namespace {

struct Line {
  std::size_t number = 0;        // 1-based line number in the file
  std::string content;           // without the comment, trimmed
  std::string comment;           // text after '#', trimmed
};

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string t;
  while (is >> t) out.push_back(t);
  return out;
}

class Parser {
 public:
  Parser(std::istream& in, std::string name, const LammpsDataReader::Options& options)
      : name_(std::move(name)), options_(options) {
    std::string raw;
    std::size_t n = 0;
    while (std::getline(in, raw)) {
      ++n;
      Line l;
      l.number = n;
      const auto hash = raw.find('#');
      l.content = trim(std::string_view(raw).substr(0, hash));
      if (hash != std::string::npos) l.comment = trim(std::string_view(raw).substr(hash + 1));
      if (n == 1) l.comment = trim(raw);  // the title line is all "comment"
      lines_.push_back(std::move(l));
    }
    if (in.bad()) fail(0, "read error");
  }

  LammpsData run() {
    if (lines_.empty()) fail(0, "empty file (not a LAMMPS data file)");
    data_.title = lines_[0].comment;
    noteUnits();
    std::size_t i = 1;
    i = parseHeader(i);
    checkHeader();
    while (i < lines_.size()) i = parseSection(i);
    finish();
    return std::move(data_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    if (line == 0) throw InputError(fmt::format("{}: {}", name_, what));
    throw InputError(fmt::format("{}:{}: {}", name_, line, what));
  }

  double toDouble(const std::string& t, std::size_t line, const char* what) const {
    double v = 0.0;
    const char* b = t.data();
    const char* e = t.data() + t.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
      fail(line, fmt::format("{}: expected a finite number, got '{}'", what, t));
    return v;
  }

  std::int64_t toInt(const std::string& t, std::size_t line, const char* what) const {
    std::int64_t v = 0;
    const char* b = t.data();
    const char* e = t.data() + t.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) fail(line, fmt::format("{}: expected an integer, got '{}'", what, t));
    return v;
  }

  void noteUnits() {
    const auto p = data_.title.find("units = ");
    if (p == std::string::npos) return;
    const std::string units = tokens(data_.title.substr(p + 8)).front();
    if (units != "lj")
      data_.notes.push_back(fmt::format("{}: written with units = {}; values are read as they are "
                                        "(granlc uses d = 1, rho = 1, P = 1: docs/model.md §1)",
                                        name_, units));
  }

  static bool isSectionLine(const Line& l) {
    return !l.content.empty() && std::isalpha(static_cast<unsigned char>(l.content.front()));
  }

  // Header: lines until the first section keyword.
  std::size_t parseHeader(std::size_t i) {
    for (; i < lines_.size(); ++i) {
      const Line& l = lines_[i];
      if (l.content.empty()) continue;
      if (isSectionLine(l)) return i;
      const auto t = tokens(l.content);
      const auto words = [&](std::size_t from) {
        std::string s;
        for (std::size_t k = from; k < t.size(); ++k) s += (k > from ? " " : "") + t[k];
        return s;
      };
      if (t.size() >= 3 && (words(2) == "xlo xhi" || words(2) == "ylo yhi" || words(2) == "zlo zhi")) {
        const int axis = words(2)[0] - 'x';
        const double lo = toDouble(t[0], l.number, "box lower bound");
        const double hi = toDouble(t[1], l.number, "box upper bound");
        if (!(hi > lo)) fail(l.number, fmt::format("box bounds: need {}hi > {}lo, got {} {}", words(2)[0], words(2)[0], lo, hi));
        data_.origin[axis] = lo;
        data_.lengths[axis] = hi - lo;
        haveBounds_[static_cast<std::size_t>(axis)] = true;
        continue;
      }
      if (t.size() == 6 && words(3) == "xy xz yz") {
        data_.tiltXY = toDouble(t[0], l.number, "xy tilt");
        xz_ = toDouble(t[1], l.number, "xz tilt");
        yz_ = toDouble(t[2], l.number, "yz tilt");
        tiltLine_ = l.number;
        continue;
      }
      if (t.size() >= 2) {
        const std::int64_t n = toInt(t[0], l.number, "header count");
        const std::string what = words(1);
        if (what == "atoms") {
          if (n < 1) fail(l.number, fmt::format("atoms: need at least 1, got {}", n));
          atoms_ = n;
          continue;
        }
        if (what == "atom types") {
          if (n < 1) fail(l.number, fmt::format("atom types: need at least 1, got {}", n));
          data_.atomTypes = static_cast<int>(n);
          continue;
        }
        static const std::set<std::string> zeroOnly = {
            "bonds", "angles", "dihedrals", "impropers", "bond types", "angle types",
            "dihedral types", "improper types", "ellipsoids", "lines", "triangles", "bodies",
            "extra bond per atom", "extra angle per atom", "extra dihedral per atom",
            "extra improper per atom", "extra special per atom"};
        if (zeroOnly.count(what)) {
          if (n != 0)
            fail(l.number, fmt::format("'{}' = {}: granlc reads atom style sphere only (no topology or "
                                       "aspherical bodies)", what, n));
          continue;
        }
      }
      fail(l.number, fmt::format("unsupported header line '{}'", l.content));
    }
    return i;
  }

  void checkHeader() const {
    if (atoms_ == 0) fail(0, "header has no 'N atoms' line");
    if (data_.atomTypes == 0) fail(0, "header has no 'N atom types' line");
    static const char* bounds[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    for (std::size_t a = 0; a < 3; ++a)
      if (!haveBounds_[a]) fail(0, fmt::format("header has no '{}' line", bounds[a]));
    const double scale = data_.lengths.maxCoeff();
    if (std::abs(xz_) > 1e-12 * scale || std::abs(yz_) > 1e-12 * scale)
      fail(tiltLine_, fmt::format("xz/yz tilt ({}, {}): only an xy tilt (a Lees–Edwards offset) is "
                                  "supported, xz and yz must be 0", xz_, yz_));
  }

  // One section starting at lines_[i] (its keyword line); returns the index after it.
  std::size_t parseSection(std::size_t i) {
    const Line& head = lines_[i];
    if (head.content.empty()) return i + 1;
    if (!isSectionLine(head))
      fail(head.number, fmt::format("expected a section keyword, got '{}'", head.content));
    const std::string key = head.content;
    std::size_t j = i + 1;
    std::vector<const Line*> body;
    for (; j < lines_.size() && !isSectionLine(lines_[j]); ++j)
      if (!lines_[j].content.empty()) body.push_back(&lines_[j]);

    if (key == "Atoms") {
      if (sawAtoms_) fail(head.number, "second Atoms section");
      sawAtoms_ = true;
      const std::string style = head.comment.empty() ? std::string() : tokens(head.comment).front();
      if (!style.empty() && style != "sphere")
        fail(head.number, fmt::format("Atoms section of atom style '{}': granlc reads atom style sphere "
                                      "only (id type diameter density x y z)", style));
      parseAtoms(head, body);
    } else if (key == "Velocities") {
      if (sawVelocities_) fail(head.number, "second Velocities section");
      sawVelocities_ = true;
      parseVelocities(head, body);
    } else if (key == "Masses" || key == "Pair Coeffs" || key == "PairIJ Coeffs" ||
               key == "Atom Type Labels") {
      data_.notes.push_back(fmt::format("{}:{}: section '{}' ignored (atom style sphere takes the mass "
                                        "from diameter and density; contact parameters come from granlc)",
                                        name_, head.number, key));
    } else {
      static const std::set<std::string> known = {
          "Bonds", "Angles", "Dihedrals", "Impropers", "Ellipsoids", "Lines", "Triangles", "Bodies",
          "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs", "Improper Coeffs", "BondBond Coeffs",
          "BondAngle Coeffs", "MiddleBondTorsion Coeffs", "EndBondTorsion Coeffs",
          "AngleTorsion Coeffs", "AngleAngleTorsion Coeffs", "BondBond13 Coeffs", "AngleAngle Coeffs"};
      if (known.count(key))
        fail(head.number, fmt::format("section '{}' is not supported (granlc reads atom style sphere only)", key));
      fail(head.number, fmt::format("unknown section or malformed line '{}'", key));
    }
    return j;
  }

  void parseAtoms(const Line& head, const std::vector<const Line*>& body) {
    if (static_cast<std::int64_t>(body.size()) != atoms_)
      fail(head.number, fmt::format("Atoms section has {} lines, the header says {} atoms", body.size(), atoms_));
    Particles& p = data_.particles;
    p.resize(body.size());
    data_.type.assign(body.size(), 0);
    for (std::size_t k = 0; k < body.size(); ++k) {
      const Line& l = *body[k];
      const auto t = tokens(l.content);
      if (t.size() != 7 && t.size() != 10)
        fail(l.number, fmt::format("Atoms (sphere) line needs 7 or 10 columns 'id type diameter density x y z "
                                   "[ix iy iz]', got {}", t.size()));
      const std::int64_t id = toInt(t[0], l.number, "atom id");
      if (id < 1) fail(l.number, fmt::format("atom id: must be >= 1, got {}", id));
      if (!index_.emplace(id, k).second) fail(l.number, fmt::format("atom id {} appears twice", id));
      const std::int64_t type = toInt(t[1], l.number, "atom type");
      if (type < 1 || type > data_.atomTypes)
        fail(l.number, fmt::format("atom type: must be in [1, {}], got {}", data_.atomTypes, type));
      const double d = toDouble(t[2], l.number, "diameter");
      if (!(d > 0.0))
        fail(l.number, fmt::format("diameter: must be > 0 (point particles are not grains), got {}", d));
      const double rho = toDouble(t[3], l.number, "density");
      if (!(rho > 0.0)) fail(l.number, fmt::format("density: must be > 0, got {}", rho));
      Vec3 x;
      for (int c = 0; c < 3; ++c) x[c] = toDouble(t[static_cast<std::size_t>(4 + c)], l.number, "position");
      if (t.size() == 10)
        for (std::size_t c = 7; c < 10; ++c) (void)toInt(t[c], l.number, "image flag");
      const double r = 0.5 * d;
      p.id[k] = static_cast<std::uint64_t>(id);
      data_.type[k] = static_cast<int>(type);
      p.x[k] = x - data_.origin;
      p.radius[k] = r;
      p.semiAxes[k] = Vec3::Constant(r);
      p.mass[k] = rho * std::numbers::pi * d * d * d / 6.0;
      p.inertia[k] = Vec3::Constant(0.4 * p.mass[k] * r * r);
    }
  }

  void parseVelocities(const Line& head, const std::vector<const Line*>& body) {
    if (static_cast<std::int64_t>(body.size()) != atoms_)
      fail(head.number,
           fmt::format("Velocities section has {} lines, the header says {} atoms", body.size(), atoms_));
    for (const Line* lp : body) {
      const Line& l = *lp;
      const auto t = tokens(l.content);
      if (t.size() != 7)
        fail(l.number, fmt::format("Velocities (sphere) line needs 7 columns 'id vx vy vz wx wy wz', got {}", t.size()));
      const std::int64_t id = toInt(t[0], l.number, "atom id");
      Vec3 v, w;
      for (int c = 0; c < 3; ++c) {
        v[c] = toDouble(t[static_cast<std::size_t>(1 + c)], l.number, "velocity");
        w[c] = toDouble(t[static_cast<std::size_t>(4 + c)], l.number, "angular velocity");
      }
      if (!velocity_.emplace(id, std::make_pair(v, w)).second)
        fail(l.number, fmt::format("velocity of atom id {} given twice", id));
      velocityLine_[id] = l.number;
    }
  }

  static double reduce(double x, double L) {
    double r = x - std::floor(x / L) * L;
    if (r >= L) r -= L;  // x a hair below 0 rounds to L
    if (r < 0.0) r = 0.0;
    return r;
  }

  void finish() {
    if (!sawAtoms_) fail(0, "no Atoms section");
    if (!sawVelocities_ && options_.requireVelocities) fail(0, "no Velocities section");
    Particles& p = data_.particles;
    for (const auto& [id, line] : velocityLine_)
      if (!index_.count(id)) fail(line, fmt::format("velocity given for atom id {}, which is not in Atoms", id));
    for (const auto& [id, k] : index_) {
      const auto it = velocity_.find(id);
      if (it == velocity_.end()) continue;  // only without Velocities (counts checked above)
      p.v[k] = it->second.first;
      p.omega[k] = it->second.second;
    }
    data_.hasVelocities = sawVelocities_;

    // Into the primary box: y crossings move by the box vector (xy, Ly, 0), then x and z
    // are periodic.
    const Vec3& L = data_.lengths;
    std::size_t moved = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      Vec3 x = p.x[k];
      const double ny = std::floor(x.y() / L.y());
      x.y() -= ny * L.y();
      x.x() -= ny * data_.tiltXY;
      // inside the (possibly tilted) cell: x ∈ [xy·y/Ly, xy·y/Ly + Lx), y ∈ [0, Ly), z ∈ [0, Lz)
      const double left = data_.tiltXY * x.y() / L.y();
      if (ny != 0.0 || x.x() < left || x.x() >= left + L.x() || x.z() < 0.0 || x.z() >= L.z()) ++moved;
      x = Vec3(reduce(x.x(), L.x()), reduce(x.y(), L.y()), reduce(x.z(), L.z()));
      p.x[k] = x;
    }
    if (moved > 0)
      data_.notes.push_back(fmt::format("{}: {} grains outside the primary box were mapped into it "
                                        "(velocities unchanged)", name_, moved));

    data_.offset = reduce(data_.tiltXY, L.x());
    if (data_.tiltXY != 0.0)
      data_.notes.push_back(fmt::format("{}: xy tilt {} of a LAMMPS-deformed box mapped to the "
                                        "Lees–Edwards offset {} (image above displaced by +offset in x)",
                                        name_, data_.tiltXY, data_.offset));

    // Sort by id (SnapshotSeries and the checkpoints keep grains in id order).
    std::vector<std::size_t> order(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    Particles s;
    s.resize(p.size());
    std::vector<int> type(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t o = order[k];
      s.id[k] = p.id[o];
      s.x[k] = p.x[o];
      s.v[k] = p.v[o];
      s.omega[k] = p.omega[o];
      s.q[k] = p.q[o];
      s.semiAxes[k] = p.semiAxes[o];
      s.radius[k] = p.radius[o];
      s.mass[k] = p.mass[o];
      s.inertia[k] = p.inertia[o];
      type[k] = data_.type[o];
    }
    data_.particles = std::move(s);
    data_.type = std::move(type);
  }

  std::string name_;
  LammpsDataReader::Options options_;
  std::vector<Line> lines_;
  LammpsData data_;
  std::int64_t atoms_ = 0;
  bool haveBounds_[3] = {false, false, false};
  double xz_ = 0.0, yz_ = 0.0;
  std::size_t tiltLine_ = 0;
  bool sawAtoms_ = false, sawVelocities_ = false;
  std::unordered_map<std::int64_t, std::size_t> index_;
  std::unordered_map<std::int64_t, std::pair<Vec3, Vec3>> velocity_;
  std::map<std::int64_t, std::size_t> velocityLine_;
};

}  // namespace

LammpsData LammpsDataReader::read(const std::string& path) { return read(path, Options{}); }

LammpsData LammpsDataReader::read(const std::string& path, const Options& options) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the LAMMPS data file", path));
  return parse(in, path, options);
}

LammpsData LammpsDataReader::parse(std::istream& in, const std::string& name, const Options& options) {
  Parser parser(in, name, options);
  return parser.run();
}

}  // namespace granlc::dem

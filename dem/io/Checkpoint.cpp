#include "dem/io/Checkpoint.hpp"

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/Version.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"

namespace granlc::dem {

namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + static_cast<std::size_t>(c)] = v[i][c];
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& d, std::size_t n, const std::string& what,
                            const std::string& file) {
  if (d.size() != 3 * n) throw InputError(file + ": checkpoint dataset " + what + " has the wrong size");
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

void writeVec3(io::H5Output& out, const std::string& name, const std::vector<Vec3>& v) {
  out.write(name, flatten(v), {v.size(), 3});
}

// FNV-1a (64 bit) over the bytes of every value, in a fixed order.
class Digest {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001b3ULL;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
  void vecs(const std::vector<Vec3>& v) {
    value(v.size());
    for (const Vec3& x : v) bytes(x.data(), 3 * sizeof(double));
  }
  std::string hex() const { return fmt::format("{:016x}", h_); }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

void digestParticles(Digest& h, const Particles& p) {
  h.array(p.id);
  h.vecs(p.x);
  h.vecs(p.v);
  h.vecs(p.omega);
  h.value(p.q.size());
  for (const Quat& q : p.q) h.bytes(q.coeffs().data(), 4 * sizeof(double));
  h.vecs(p.semiAxes);
  h.array(p.radius);
  h.array(p.mass);
  h.vecs(p.inertia);
  h.vecs(p.force);
  h.vecs(p.torque);
}

void digestContacts(Digest& h, const std::vector<ContactHistory::Entry>& contacts) {
  h.value(contacts.size());
  for (const auto& e : contacts) {
    h.value(e.idI);
    h.value(e.idJ);
    h.bytes(e.state.spring.data(), 3 * sizeof(double));
    h.value(static_cast<unsigned char>(e.active));
    h.value(static_cast<unsigned char>(e.warm.valid));
    if (e.warm.valid) {
      h.value(e.warmOwner);
      h.bytes(e.warm.normalInBodyI.data(), 3 * sizeof(double));
    }
  }
}

}  // namespace

// Everything a resume reads, in a fixed order: a checkpoint whose stored checksum differs
// from this was changed or damaged after granlc wrote it.
std::string Checkpoint::checksum(const CheckpointData& d) {
  Digest h;
  h.value(d.config.size());
  for (const auto& [k, v] : d.config) {
    h.text(k);
    h.text(v);
  }
  digestParticles(h, d.particles);
  h.bytes(d.lengths.data(), 3 * sizeof(double));
  for (const double x : {d.offset, d.shift, d.shearRate}) h.value(x);
  h.vecs(d.neighbor.x);
  h.bytes(d.neighbor.lengths.data(), 3 * sizeof(double));
  for (const double x : {d.neighbor.offset, d.neighbor.shift, d.neighbor.shearRate}) h.value(x);
  h.value(d.neighbor.version);
  digestContacts(h, d.contacts);
  for (const auto& [k, v] : d.scalars) {
    h.text(k);
    h.value(v);
  }
  for (const auto& [k, v] : d.counters) {
    h.text(k);
    h.value(v);
  }
  h.text(d.rng);
  h.value(d.series.size());
  for (std::size_t c = 0; c < TimeSeries::kColumns; ++c) h.array(d.series.at(c));
  h.value(d.snapshots.grains);
  h.array(d.snapshots.strain);
  h.array(d.snapshots.orientation);
  h.array(d.snapshots.omega);
  if (d.images) {  // (absent from checkpoints of an earlier granlc, whose checksums stay valid)
    for (const Lattice3& c : d.particles.image) h.bytes(c.data(), 3 * sizeof(std::int64_t));
    for (const Lattice3& c : d.neighbor.image) h.bytes(c.data(), 3 * sizeof(std::int64_t));
    for (const auto& e : d.contacts) h.bytes(e.image.data(), 3 * sizeof(std::int64_t));
  }
  return h.hex();
}

namespace {

void writeLattice(io::H5Output& out, const std::string& name, const std::vector<Lattice3>& v) {
  std::vector<std::int64_t> flat;
  flat.reserve(3 * v.size());
  for (const Lattice3& c : v) flat.insert(flat.end(), {c.x(), c.y(), c.z()});
  out.write(name, flat, {v.size(), 3});
}

std::vector<Lattice3> readLattice(const io::H5Input& in, const std::string& name, std::size_t n,
                                  const std::string& path) {
  const std::vector<std::int64_t> flat = in.readInts(name);
  if (flat.size() != 3 * n) throw InputError(path + ": checkpoint dataset " + name + " has the wrong size");
  std::vector<Lattice3> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = Lattice3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}

}  // namespace

void Checkpoint::write(const std::string& path, const CheckpointData& d) {
  io::H5Output out(path, "checkpoint");
  out.attribute("/checkpoint", "format", std::string(kFormat));
  out.attribute("/checkpoint", "format_version", kFormatVersion);
  out.attribute("/checkpoint", "checksum", checksum(d));
  out.attribute("/checkpoint", "granlc_version", std::string(kVersion));
  for (const auto& [k, v] : d.config) out.attribute("/checkpoint/config", k, v);

  const Particles& p = d.particles;
  const std::size_t n = p.size();
  out.write("particles/id", std::vector<std::int64_t>(p.id.begin(), p.id.end()));
  writeVec3(out, "particles/x", p.x);
  writeVec3(out, "particles/v", p.v);
  writeVec3(out, "particles/omega", p.omega);
  std::vector<double> q(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    q[4 * i] = p.q[i].w();
    q[4 * i + 1] = p.q[i].x();
    q[4 * i + 2] = p.q[i].y();
    q[4 * i + 3] = p.q[i].z();
  }
  out.write("particles/q", q, {n, 4});
  writeVec3(out, "particles/semi_axes", p.semiAxes);
  out.write("particles/radius", p.radius);
  out.write("particles/mass", p.mass);
  writeVec3(out, "particles/inertia", p.inertia);
  writeVec3(out, "particles/force", p.force);
  writeVec3(out, "particles/torque", p.torque);

  out.write("box/lengths", std::vector<double>{d.lengths.x(), d.lengths.y(), d.lengths.z()});
  out.write("box/offset", d.offset);
  out.write("box/shift", d.shift);
  out.write("box/shear_rate", d.shearRate);

  writeVec3(out, "neighbor/x", d.neighbor.x);
  out.write("neighbor/lengths", std::vector<double>{d.neighbor.lengths.x(), d.neighbor.lengths.y(), d.neighbor.lengths.z()});
  out.write("neighbor/offset", d.neighbor.offset);
  out.write("neighbor/shift", d.neighbor.shift);
  out.write("neighbor/shear_rate", d.neighbor.shearRate);
  out.write("neighbor/version", static_cast<std::int64_t>(d.neighbor.version));

  std::vector<std::int64_t> idI, idJ;
  std::vector<Vec3> spring, warmNormal;
  std::vector<std::int64_t> active, warmOwner;
  bool anyWarm = false;
  for (const auto& e : d.contacts) {
    idI.push_back(static_cast<std::int64_t>(e.idI));
    idJ.push_back(static_cast<std::int64_t>(e.idJ));
    spring.push_back(e.state.spring);
    active.push_back(e.active ? 1 : 0);
    warmOwner.push_back(e.warm.valid ? static_cast<std::int64_t>(e.warmOwner) : 0);
    warmNormal.push_back(e.warm.normalInBodyI);
    anyWarm = anyWarm || e.warm.valid || !e.active;
  }
  std::vector<Lattice3> flags = p.image, build = d.neighbor.image, keys;
  flags.resize(n, Lattice3::Zero());
  build.resize(d.neighbor.x.size(), Lattice3::Zero());
  for (const auto& e : d.contacts) keys.push_back(e.image);
  writeLattice(out, "particles/image", flags);
  writeLattice(out, "neighbor/image", build);
  writeLattice(out, "contacts/image", keys);
  out.write("contacts/id_i", idI);
  out.write("contacts/id_j", idJ);
  writeVec3(out, "contacts/spring", spring);
  if (anyWarm) {  // non-spherical grains: the warm starts (docs/dem-shapes.md)
    out.write("contacts/active", active);
    out.write("contacts/warm_owner", warmOwner);  // 0: no warm start
    writeVec3(out, "contacts/warm_normal", warmNormal);
  }

  for (const auto& [k, v] : d.scalars) out.write("state/" + k, v);
  for (const auto& [k, v] : d.counters) out.write("state/counter_" + k, v);
  out.writeString("state/rng", d.rng);

  d.series.write(out, "timeseries");
  const SnapshotSeries& s = d.snapshots;
  out.write("snapshots/grains", static_cast<std::int64_t>(s.grains));
  out.write("snapshots/strain", s.strain);
  out.write("snapshots/orientation", s.orientation, {s.frames(), s.grains, 3});
  out.write("snapshots/omega", s.omega, {s.frames(), s.grains, 3});
  out.commit();
}

namespace {

// The format attribute and version of /checkpoint; InputError naming the file otherwise.
void checkFormat(const io::H5Input& in, const std::string& path) {
  if (!in.isGroup("/checkpoint") || !in.hasAttribute("/checkpoint", "format") ||
      in.attributeString("/checkpoint", "format") != Checkpoint::kFormat)
    throw InputError(path + ": not a granlc dem checkpoint (no /checkpoint format attribute \"" +
                     std::string(Checkpoint::kFormat) + "\")");
  const std::int64_t version = in.attributeInt("/checkpoint", "format_version");
  if (version != Checkpoint::kFormatVersion)
    throw InputError(fmt::format("{}: checkpoint format version {} (this granlc reads version {})", path, version,
                                 Checkpoint::kFormatVersion));
}

Particles readParticles(const io::H5Input& in, const std::string& path) {
  Particles p;
  const std::vector<std::int64_t> ids = in.readInts("particles/id");
  const std::size_t n = ids.size();
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.id[i] = static_cast<std::uint64_t>(ids[i]);
  p.x = unflatten(in.readDoubles("particles/x"), n, "particles/x", path);
  p.v = unflatten(in.readDoubles("particles/v"), n, "particles/v", path);
  p.omega = unflatten(in.readDoubles("particles/omega"), n, "particles/omega", path);
  const std::vector<double> q = in.readDoubles("particles/q");
  if (q.size() != 4 * n) throw InputError(path + ": checkpoint dataset particles/q has the wrong size");
  for (std::size_t i = 0; i < n; ++i) p.q[i] = Quat(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
  p.semiAxes = unflatten(in.readDoubles("particles/semi_axes"), n, "particles/semi_axes", path);
  p.radius = in.readDoubles("particles/radius");
  p.mass = in.readDoubles("particles/mass");
  if (p.radius.size() != n || p.mass.size() != n) throw InputError(path + ": checkpoint particle arrays differ in size");
  p.inertia = unflatten(in.readDoubles("particles/inertia"), n, "particles/inertia", path);
  p.force = unflatten(in.readDoubles("particles/force"), n, "particles/force", path);
  p.torque = unflatten(in.readDoubles("particles/torque"), n, "particles/torque", path);
  return p;
}

// /box into d, and the neighbour list's build state of n grains.
void readBoxAndNeighbors(const io::H5Input& in, const std::string& path, std::size_t n, CheckpointData& d) {
  const std::vector<double> L = in.readDoubles("box/lengths");
  if (L.size() != 3) throw InputError(path + ": checkpoint box/lengths must have 3 entries");
  d.lengths = Vec3(L[0], L[1], L[2]);
  d.offset = in.readDouble("box/offset");
  d.shift = in.readDouble("box/shift");
  d.shearRate = in.readDouble("box/shear_rate");

  d.neighbor.x = unflatten(in.readDoubles("neighbor/x"), n, "neighbor/x", path);
  const std::vector<double> NL = in.readDoubles("neighbor/lengths");
  if (NL.size() != 3) throw InputError(path + ": checkpoint neighbor/lengths must have 3 entries");
  d.neighbor.lengths = Vec3(NL[0], NL[1], NL[2]);
  d.neighbor.offset = in.readDouble("neighbor/offset");
  d.neighbor.shift = in.readDouble("neighbor/shift");
  d.neighbor.shearRate = in.readDouble("neighbor/shear_rate");
  d.neighbor.version = static_cast<std::uint64_t>(in.readInt("neighbor/version"));
}

// The contact histories, with the warm starts of non-spherical grains when stored.
std::vector<ContactHistory::Entry> readContacts(const io::H5Input& in, const std::string& path) {
  const std::vector<std::int64_t> idI = in.readInts("contacts/id_i"), idJ = in.readInts("contacts/id_j");
  if (idJ.size() != idI.size()) throw InputError(path + ": checkpoint contact arrays differ in size");
  const std::vector<Vec3> spring = unflatten(in.readDoubles("contacts/spring"), idI.size(), "contacts/spring", path);
  const bool warm = in.exists("contacts/warm_owner");
  std::vector<std::int64_t> active, owner;
  std::vector<Vec3> warmNormal;
  if (warm) {
    if (!in.exists("contacts/warm_normal"))
      throw InputError(path + ": checkpoint written by an older granlc (midway-point warm starts, "
                              "no contacts/warm_normal); start the run again");
    active = in.readInts("contacts/active");
    owner = in.readInts("contacts/warm_owner");
    warmNormal = unflatten(in.readDoubles("contacts/warm_normal"), idI.size(), "contacts/warm_normal", path);
    if (active.size() != idI.size() || owner.size() != idI.size())
      throw InputError(path + ": checkpoint warm-start arrays differ in size");
  }
  std::vector<ContactHistory::Entry> contacts;
  for (std::size_t k = 0; k < idI.size(); ++k) {
    ContactHistory::Entry e;
    e.idI = static_cast<std::uint64_t>(idI[k]);
    e.idJ = static_cast<std::uint64_t>(idJ[k]);
    e.state.spring = spring[k];
    if (warm) {
      e.active = active[k] != 0;
      if (owner[k] != 0) {
        e.warm.valid = true;
        e.warm.normalInBodyI = warmNormal[k];
        e.warmOwner = static_cast<std::uint64_t>(owner[k]);
      }
    }
    contacts.push_back(e);
  }
  return contacts;
}

// /state into d: the protocol scalars and counters, and the random-number generator.
void readProtocolState(const io::H5Input& in, CheckpointData& d) {
  for (const std::string& k : in.children("state")) {
    if (k == "rng") continue;
    if (k.rfind("counter_", 0) == 0)
      d.counters[k.substr(8)] = in.readInt("state/" + k);
    else
      d.scalars[k] = in.readDouble("state/" + k);
  }
  d.rng = in.readString("state/rng");
}

SnapshotSeries readSnapshots(const io::H5Input& in, const std::string& path) {
  SnapshotSeries s;
  s.grains = static_cast<std::size_t>(in.readInt("snapshots/grains"));
  s.strain = in.readDoubles("snapshots/strain");
  const std::vector<double> o = in.readDoubles("snapshots/orientation"), w = in.readDoubles("snapshots/omega");
  if (o.size() != s.frames() * s.grains * 3 || w.size() != o.size())
    throw InputError(path + ": checkpoint snapshot arrays have the wrong size");
  s.orientation.assign(o.begin(), o.end());
  s.omega.assign(w.begin(), w.end());
  return s;
}

}  // namespace

CheckpointData Checkpoint::read(const std::string& path) {
  io::H5Input in(path);
  checkFormat(in, path);
  CheckpointData d;
  for (const std::string& k : in.attributeNames("/checkpoint/config"))
    d.config[k] = in.attributeString("/checkpoint/config", k);
  d.particles = readParticles(in, path);
  readBoxAndNeighbors(in, path, d.particles.size(), d);
  d.contacts = readContacts(in, path);
  d.images = in.exists("particles/image");
  if (d.images) {
    d.particles.image = readLattice(in, "particles/image", d.particles.size(), path);
    d.neighbor.image = readLattice(in, "neighbor/image", d.neighbor.x.size(), path);
    const std::vector<Lattice3> keys = readLattice(in, "contacts/image", d.contacts.size(), path);
    for (std::size_t k = 0; k < keys.size(); ++k) d.contacts[k].image = keys[k];
  } else {
    for (auto& e : d.contacts) e.imageKnown = false;
  }
  readProtocolState(in, d);
  d.series = TimeSeries::read(in, "timeseries");
  d.snapshots = readSnapshots(in, path);
  if (!in.hasAttribute("/checkpoint", "checksum") || in.attributeString("/checkpoint", "checksum") != checksum(d))
    throw InputError(path + ": checkpoint checksum mismatch: the file was changed or damaged after granlc wrote it "
                            "and cannot be resumed (start the run again or use an earlier checkpoint)");
  return d;
}

}  // namespace granlc::dem

#pragma once
// Checkpoints of a `granlc dem` run: everything needed to continue bit for bit (same build
// and thread count; docs/dem.md "Determinism"). Written atomically through io::H5Output
// (temporary file renamed into place), read back with io::H5Input.
//
// File layout (HDF5):
//   /checkpoint            attributes format = "granlc-dem-checkpoint", format_version (2),
//                          granlc_version, checksum (Checkpoint::checksum of the contents); group /checkpoint/config: one string attribute
//                          per DemConfig key (the value as text) — a resume with a different
//                          configuration (other than the run-control keys) is refused
//   /particles/*           id, x, v, omega, q (w, x, y, z), semi_axes, radius, mass,
//                          inertia, force, torque (the forces of the last step: the next
//                          half kick uses them)
//   /box/*                 lengths, offset, shift, shear_rate
//   /neighbor/*            the last build: x, lengths, offset, shift, shear_rate, version
//   /contacts/*            id_i, id_j, spring (the contact history, canonical id_i < id_j);
//                          non-spherical grains add active (0: only a warm start),
//                          warm_owner (grain id of the body frame, 0: none), warm_normal
//   /state/*               protocol scalars (DemSimulation), the RNG state (text)
//   /timeseries/*, /snapshots/*   what has been accumulated so far
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dem/contact/ContactHistory.hpp"
#include "dem/forces/NeighborList.hpp"
#include "dem/Particles.hpp"
#include "dem/measure/SnapshotSeries.hpp"
#include "dem/measure/TimeSeries.hpp"

namespace granlc::dem {

struct CheckpointData {
  std::map<std::string, std::string> config;  // key -> value text
  Particles particles;
  Vec3 lengths = Vec3::Ones();
  double offset = 0.0, shift = 0.0, shearRate = 0.0;
  NeighborList::BuildState neighbor;
  std::vector<ContactHistory::Entry> contacts;
  std::map<std::string, double> scalars;        // protocol state (DemSimulation)
  std::map<std::string, std::int64_t> counters;  // protocol counters (DemSimulation)
  std::string rng;
  TimeSeries series;
  SnapshotSeries snapshots;
  // Image flags and keys stored (particles/image, neighbor/image, contacts/image). A
  // checkpoint of an earlier granlc has none: the flags are zero and the contacts go to the
  // first image of their pair (ContactHistory::Entry::imageKnown).
  bool images = true;
};

class Checkpoint {
 public:
  static constexpr const char* kFormat = "granlc-dem-checkpoint";
  static constexpr std::int64_t kFormatVersion = 2;

  static void write(const std::string& path, const CheckpointData& data);
  // InputError naming the file if it is unreadable, not a granlc dem checkpoint, of
  // another format version, or its checksum does not match its contents.
  static CheckpointData read(const std::string& path);
  // FNV-1a 64 (hex) of everything a resume reads, in a fixed order; stored as the
  // /checkpoint attribute "checksum" and compared by read().
  static std::string checksum(const CheckpointData& data);
};

}  // namespace granlc::dem

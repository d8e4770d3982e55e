#pragma once
// Per-contact state keyed by the pair of grain ids (docs/dem.md "Contact history").
//
// Storage is aligned with the neighbour half list: one slot per listed pair (slot k is
// the k-th entry of the CSR list, O(1) in the force loop). A slot is *active* while its
// pair touches: created on first touch with a zero spring (touch), erased when the pair
// separates (erase). When the list changes (its version, or its size) bind() carries the
// active entries over to the new list by key; entries whose pair is no longer listed are
// dropped (a touching pair is always listed, so this only happens for separated pairs).
//
// Orientation: the spring ξ of slot k is the displacement of the list's j relative to its
// i. The key remembers which grain id was i; when a rebuild (e.g. after a spatial sort)
// lists the pair the other way round, the spring changes sign. entries() exports the
// canonical form id_i < id_j (ξ = displacement of id_j relative to id_i); insert()
// imports the same (for checkpoints) and takes effect at the next bind().
//
// Warm starts (non-spherical grains, docs/dem-shapes.md): enableWarmStarts() allocates a
// separate array of ContactWarmStart, one per slot, independent of `active` (a pair that
// passed the prefilter but does not touch keeps its normal too). The normal is in the
// body frame of the list's i (ShapeContact); Entry::warmOwner records that grain's id.
// bind() carries valid warm starts over by key; when the new list has the pair the other
// way round the warm start is dropped (a cold start is always correct). entries() exports
// them with their owner, insert() imports them, so a checkpoint restores them exactly.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dem/forces/NeighborList.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;

// A non-owning view of a CSR half list (what NeighborList provides): partners of row i are
// neighbors[offsets[i] … offsets[i+1]), slot index = position in neighbors.
struct PairListView {
  const std::uint32_t* offsets = nullptr;  // rows + 1 entries
  const std::uint32_t* neighbors = nullptr;
  std::size_t rows = 0;
  std::size_t pairs = 0;
  std::uint64_t version = 0;

  static PairListView of(const NeighborList& list) {
    const auto& o = list.offsets();
    const auto& nb = list.neighbors();
    return {o.data(), nb.data(), o.empty() ? 0 : o.size() - 1, nb.size(), list.version()};
  }
  // For hand-built lists (tests, benchmarks): offsets.size() = rows + 1.
  static PairListView of(const std::vector<std::uint32_t>& offsets, const std::vector<std::uint32_t>& neighbors,
                         std::uint64_t version) {
    return {offsets.data(), neighbors.data(), offsets.empty() ? 0 : offsets.size() - 1, neighbors.size(), version};
  }
};

// The state of one contact. Non-spheres add the warm start of the common normal (ContactWarmStart).
struct ContactState {
  Vec3 spring = Vec3::Zero();  // Mindlin tangential spring ξ (j relative to i)
};

class ContactHistory {
 public:
  struct Entry {
    std::uint64_t idI = 0, idJ = 0;  // entries(): idI < idJ
    ContactState state;
    bool active = true;            // false: only a warm start is carried (no spring)
    ContactWarmStart warm;         // valid only with warm starts enabled
    std::uint64_t warmOwner = 0;   // id of the grain whose body frame holds warm.normalInBodyI
  };

  // Make the slots match the list (remap by key when list.version/size changed or imports
  // are pending). Call before every force loop; O(1) when nothing changed.
  void bind(const Particles& p, const PairListView& list);

  // Hot-loop access, valid after bind(); k = slot index.
  bool active(std::size_t k) const { return (flags_[k] & kActive) != 0; }
  ContactState& state(std::size_t k) { return state_[k]; }
  const ContactState& state(std::size_t k) const { return state_[k]; }
  // First touch of slot k's pair (id of the list's i and j): zero spring, active.
  void touch(std::size_t k, std::uint64_t idI, std::uint64_t idJ) {
    flags_[k] |= kActive;
    state_[k] = ContactState{};
    keyI_[k] = idI;
    keyJ_[k] = idJ;
  }
  void erase(std::size_t k) {
    flags_[k] &= static_cast<std::uint8_t>(~kActive);
    state_[k] = ContactState{};
  }

  // Warm starts (allocated once enabled; call before bind()).
  void enableWarmStarts() { warmEnabled_ = true; }
  bool warmStartsEnabled() const { return warmEnabled_; }
  // Validity is a bit beside the active flag (one byte per slot: the hot loop tests it for
  // every listed pair), the normal a separate array read only for valid warm starts.
  bool warmValid(std::size_t k) const { return (flags_[k] & kWarm) != 0; }
  ContactWarmStart warm(std::size_t k) const { return {warmNormal_[k], warmValid(k)}; }
  void setWarm(std::size_t k, const ContactWarmStart& w) {
    if (w.valid) {
      warmNormal_[k] = w.normalInBodyI;
      flags_[k] |= kWarm;
    } else {
      clearWarm(k);
    }
  }
  void clearWarm(std::size_t k) { flags_[k] &= static_cast<std::uint8_t>(~kWarm); }
  // The pair of slot k is apart: no spring, no warm start.
  void forget(std::size_t k) {
    clearWarm(k);
    if (active(k)) erase(k);
  }
  std::size_t validWarmCount() const;

  std::size_t slots() const { return flags_.size(); }
  std::size_t activeCount() const;
  // Active entries (and, with warm starts, the slots holding only a valid warm start,
  // active = false) in canonical form, sorted by (idI, idJ) (deterministic).
  std::vector<Entry> entries() const;
  // Queue an entry (any orientation; stored canonically) for the next bind().
  void insert(const Entry& e);
  void clear();
  // Entries dropped at the last remap because their pair was not in the new list.
  std::size_t droppedAtLastBind() const { return dropped_; }

 private:
  struct KeyHash {
    std::size_t operator()(const std::pair<std::uint64_t, std::uint64_t>& k) const {
      return std::hash<std::uint64_t>()(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
    }
  };
  struct Carried {
    ContactState state;
    bool active = true;
    ContactWarmStart warm;
    std::uint64_t warmOwner = 0;
  };
  using Map = std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, Carried, KeyHash>;

  void remap(const Particles& p, const PairListView& list);

  static constexpr std::uint8_t kActive = 1, kWarm = 2;
  std::vector<ContactState> state_;
  std::vector<std::uint8_t> flags_;  // kActive: spring in use; kWarm: warm start valid
  std::vector<std::uint64_t> keyI_, keyJ_;
  // warm starts: per slot, and the ids of the slot's row i and partner j at the last bind
  bool warmEnabled_ = false;
  std::vector<Vec3> warmNormal_;
  std::vector<std::uint64_t> rowId_, colId_;
  Map pending_;
  bool bound_ = false;
  std::uint64_t version_ = 0;
  std::size_t rows_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace granlc::dem

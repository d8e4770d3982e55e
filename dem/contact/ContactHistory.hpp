#pragma once
// Per-contact state keyed by the pair of grain ids and the image through which they touch
// (docs/dem.md "Contact history", "Small boxes": PairListView::key, constant while the grains
// move, so a contact keeps its spring through rebuilds, wraps and Lees–Edwards turns).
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
// lists the pair the other way round, the spring and the image key change sign. entries()
// exports the canonical form id_i < id_j (ξ = displacement of id_j relative to id_i, the
// image key from id_i to id_j); insert() imports the same (for checkpoints) and takes
// effect at the next bind(). An imported entry without an image key (a checkpoint written
// before image keys existed, Entry::imageKnown = false) goes to the first slot of its pair.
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

#include "dem/forces/PairListView.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;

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
    Lattice3 image = Lattice3::Zero();  // image key from idI to idJ (PairListView::key)
    bool imageKnown = true;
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
  // (smaller id, larger id, image key from the smaller to the larger)
  struct Key {
    std::uint64_t a = 0, b = 0;
    std::int64_t kx = 0, ky = 0, kz = 0;
    bool operator==(const Key& o) const { return a == o.a && b == o.b && kx == o.kx && ky == o.ky && kz == o.kz; }
  };
  static Key canonicalKey(std::uint64_t idI, std::uint64_t idJ, const Lattice3& image) {
    return idI < idJ ? Key{idI, idJ, image.x(), image.y(), image.z()}
                     : Key{idJ, idI, -image.x(), -image.y(), -image.z()};
  }
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.a * 0x9E3779B97F4A7C15ull ^ k.b;
      for (std::int64_t c : {k.kx, k.ky, k.kz}) h = (h ^ static_cast<std::uint64_t>(c)) * 0x100000001B3ull;
      return std::hash<std::uint64_t>()(h);
    }
  };
  struct PairHash {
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
  using Map = std::unordered_map<Key, Carried, KeyHash>;
  using LegacyMap = std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, Carried, PairHash>;

  void remap(const Particles& p, const PairListView& list);

  static constexpr std::uint8_t kActive = 1, kWarm = 2;
  std::vector<ContactState> state_;
  std::vector<std::uint8_t> flags_;  // kActive: spring in use; kWarm: warm start valid
  std::vector<std::uint64_t> keyI_, keyJ_;
  std::vector<Lattice3> slotImage_;  // the list's image key of each slot at the last bind
  // warm starts: per slot, and the ids of the slot's row i and partner j at the last bind
  bool warmEnabled_ = false;
  std::vector<Vec3> warmNormal_;
  std::vector<std::uint64_t> rowId_, colId_;
  Map pending_;
  LegacyMap pendingLegacy_;  // imports without an image key
  bool bound_ = false;
  std::uint64_t version_ = 0;
  std::size_t rows_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace granlc::dem

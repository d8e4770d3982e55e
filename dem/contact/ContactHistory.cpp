#include "dem/contact/ContactHistory.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

void ContactHistory::bind(const Particles& p, const PairListView& list) {
  if (bound_ && pending_.empty() && pendingLegacy_.empty() && list.version == version_ && list.pairs == flags_.size() && list.rows == rows_)
    return;
  remap(p, list);
}

void ContactHistory::remap(const Particles& p, const PairListView& list) {
  // A new list is validated once (the force loop trusts it afterwards).
  if (list.rows > p.size()) throw InputError("contact history: neighbour list has more rows than grains");
  if (list.rows > 0 && (list.offsets[0] != 0 || list.offsets[list.rows] != list.pairs))
    throw InputError("contact history: neighbour list offsets must start at 0 and end at the pair count");
  for (std::size_t i = 0; i < list.rows; ++i)
    if (list.offsets[i + 1] < list.offsets[i]) throw InputError("contact history: neighbour list offsets must not decrease");
  for (std::size_t k = 0; k < list.pairs; ++k)
    if (list.neighbors[k] >= p.size())
      throw InputError(fmt::format("contact history: neighbour index {} out of range (N = {})", list.neighbors[k], p.size()));
  Map carry = std::move(pending_);
  pending_ = Map{};
  LegacyMap legacy = std::move(pendingLegacy_);
  pendingLegacy_ = LegacyMap{};
  // Old slots → canonical carried entries (imports take precedence: emplace keeps them).
  const bool warmOld = warmEnabled_ && warmNormal_.size() == flags_.size() && rowId_.size() == flags_.size();
  const bool imagesOld = slotImage_.size() == flags_.size();
  for (std::size_t k = 0; k < flags_.size(); ++k) {
    const bool w = warmOld && warmValid(k);
    if (!active(k) && !w) continue;
    Carried c;
    std::uint64_t a = 0, b = 0;
    if (active(k)) {
      a = keyI_[k];
      b = keyJ_[k];
      c.state = state_[k];
      if (a > b) c.state.spring = -c.state.spring;
    } else {
      a = rowId_[k];
      b = colId_[k];
      c.active = false;
    }
    if (w) {
      c.warm = warm(k);
      c.warmOwner = rowId_[k];
    }
    carry.emplace(canonicalKey(a, b, imagesOld ? slotImage_[k] : Lattice3::Zero()), c);
  }
  state_.assign(list.pairs, ContactState{});
  flags_.assign(list.pairs, 0);
  keyI_.assign(list.pairs, 0);
  keyJ_.assign(list.pairs, 0);
  slotImage_.resize(list.pairs);
  for (std::size_t k = 0; k < list.pairs; ++k) slotImage_[k] = list.key(k);
  if (warmEnabled_) {
    warmNormal_.assign(list.pairs, Vec3::UnitX());
    rowId_.assign(list.pairs, 0);
    colId_.assign(list.pairs, 0);
    for (std::size_t i = 0; i < list.rows; ++i)
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        rowId_[k] = p.id[i];
        colId_[k] = p.id[list.neighbors[k]];
      }
  }
  auto place = [&](std::uint32_t k, std::uint64_t a, std::uint64_t b, const Carried& c) {
    if (c.active) {
      flags_[k] |= kActive;
      keyI_[k] = a;
      keyJ_[k] = b;
      state_[k] = c.state;
      if (a > b) state_[k].spring = -state_[k].spring;
    }
    // the warm point lives in the body frame of its owner: kept only if that is still i
    if (warmEnabled_ && c.warm.valid && c.warmOwner == a) setWarm(k, c.warm);
  };
  if (!carry.empty() || !legacy.empty()) {
    for (std::size_t i = 0; i < list.rows; ++i) {
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const std::size_t j = list.neighbors[k];
        const std::uint64_t a = p.id[i], b = p.id[j];
        auto it = carry.find(canonicalKey(a, b, slotImage_[k]));
        if (it != carry.end()) {
          place(k, a, b, it->second);
          it->second.active = false;  // placed (counted once)
          it->second.warm.valid = false;
          continue;
        }
        auto lt = legacy.find(std::make_pair(std::min(a, b), std::max(a, b)));
        if (lt == legacy.end()) continue;
        place(k, a, b, lt->second);
        legacy.erase(lt);  // the first slot of the pair takes it
      }
    }
  }
  std::size_t activeLeft = 0;
  for (const auto& kv : carry) activeLeft += kv.second.active ? 1u : 0u;
  for (const auto& kv : legacy) activeLeft += kv.second.active ? 1u : 0u;
  dropped_ = activeLeft;
  bound_ = true;
  version_ = list.version;
  rows_ = list.rows;
}

std::size_t ContactHistory::validWarmCount() const {
  std::size_t n = 0;
  for (std::uint8_t f : flags_) n += (f & kWarm) ? 1u : 0u;
  return n;
}

std::size_t ContactHistory::activeCount() const {
  std::size_t n = 0;
  for (std::uint8_t f : flags_) n += (f & kActive) ? 1u : 0u;
  return n;
}

std::vector<ContactHistory::Entry> ContactHistory::entries() const {
  std::vector<Entry> out;
  const bool warmOn = warmEnabled_ && warmNormal_.size() == flags_.size() && rowId_.size() == flags_.size();
  for (std::size_t k = 0; k < flags_.size(); ++k) {
    const bool w = warmOn && warmValid(k);
    if (!active(k) && !w) continue;
    Entry e;
    if (active(k)) {
      e.idI = keyI_[k];
      e.idJ = keyJ_[k];
      e.state = state_[k];
    } else {
      e.idI = rowId_[k];
      e.idJ = colId_[k];
      e.active = false;
    }
    if (w) {
      e.warm = warm(k);
      e.warmOwner = rowId_[k];
    }
    e.image = slotImage_.size() == flags_.size() ? slotImage_[k] : Lattice3::Zero();
    if (e.idI > e.idJ) {
      std::swap(e.idI, e.idJ);
      e.state.spring = -e.state.spring;
      e.image = -e.image;
    }
    // Pending imports replace the active entry at the next bind().
    if (!pending_.count(canonicalKey(e.idI, e.idJ, e.image)) && !pendingLegacy_.count(std::make_pair(e.idI, e.idJ)))
      out.push_back(e);
  }
  for (const auto& [key, c] : pending_) {
    Entry e{key.a, key.b, c.state, c.active, c.warm, c.warmOwner, Lattice3(key.kx, key.ky, key.kz), true};
    out.push_back(e);
  }
  for (const auto& [key, c] : pendingLegacy_) {
    Entry e{key.first, key.second, c.state, c.active, c.warm, c.warmOwner, Lattice3::Zero(), false};
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const Entry& x, const Entry& y) {
    if (x.idI != y.idI) return x.idI < y.idI;
    if (x.idJ != y.idJ) return x.idJ < y.idJ;
    return std::lexicographical_compare(x.image.data(), x.image.data() + 3, y.image.data(), y.image.data() + 3);
  });
  return out;
}

void ContactHistory::insert(const Entry& e) {
  if (e.idI == e.idJ) throw InputError("contact history: an entry needs two distinct grain ids");
  Carried c;
  c.state = e.state;
  c.active = e.active;
  if (e.warm.valid) {
    if (e.warmOwner != e.idI && e.warmOwner != e.idJ)
      throw InputError("contact history: a warm start's owner must be one of the pair's grains");
    c.warm = e.warm;
    c.warmOwner = e.warmOwner;
  }
  if (e.idI > e.idJ) c.state.spring = -c.state.spring;
  if (e.imageKnown)
    pending_[canonicalKey(e.idI, e.idJ, e.image)] = c;
  else
    pendingLegacy_[std::make_pair(std::min(e.idI, e.idJ), std::max(e.idI, e.idJ))] = c;
}

void ContactHistory::clear() {
  state_.clear();
  flags_.clear();
  keyI_.clear();
  keyJ_.clear();
  slotImage_.clear();
  pending_.clear();
  pendingLegacy_.clear();
  warmNormal_.clear();
  rowId_.clear();
  colId_.clear();
  bound_ = false;
  dropped_ = 0;
}

}  // namespace granlc::dem

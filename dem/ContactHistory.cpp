#include "dem/ContactHistory.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

void ContactHistory::bind(const Particles& p, const PairListView& list) {
  if (bound_ && pending_.empty() && list.version == version_ && list.pairs == active_.size() && list.rows == rows_)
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
  for (std::size_t k = 0; k < active_.size(); ++k) {
    if (!active_[k]) continue;
    const std::uint64_t a = keyI_[k], b = keyJ_[k];
    ContactState s = state_[k];
    if (a > b) s.spring = -s.spring;
    carry.emplace(std::make_pair(std::min(a, b), std::max(a, b)), s);  // imports take precedence
  }
  state_.assign(list.pairs, ContactState{});
  active_.assign(list.pairs, 0);
  keyI_.assign(list.pairs, 0);
  keyJ_.assign(list.pairs, 0);
  std::size_t found = 0;
  if (!carry.empty()) {
    for (std::size_t i = 0; i < list.rows; ++i) {
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const std::size_t j = list.neighbors[k];
        const std::uint64_t a = p.id[i], b = p.id[j];
        auto it = carry.find(std::make_pair(std::min(a, b), std::max(a, b)));
        if (it == carry.end()) continue;
        active_[k] = 1;
        keyI_[k] = a;
        keyJ_[k] = b;
        state_[k] = it->second;
        if (a > b) state_[k].spring = -state_[k].spring;
        ++found;
      }
    }
  }
  dropped_ = carry.size() - std::min(found, carry.size());
  bound_ = true;
  version_ = list.version;
  rows_ = list.rows;
}

std::size_t ContactHistory::activeCount() const {
  return static_cast<std::size_t>(std::count(active_.begin(), active_.end(), std::uint8_t{1}));
}

std::vector<ContactHistory::Entry> ContactHistory::entries() const {
  std::vector<Entry> out;
  for (std::size_t k = 0; k < active_.size(); ++k) {
    if (!active_[k]) continue;
    Entry e{keyI_[k], keyJ_[k], state_[k]};
    if (e.idI > e.idJ) {
      std::swap(e.idI, e.idJ);
      e.state.spring = -e.state.spring;
    }
    // Pending imports replace the active entry at the next bind().
    if (!pending_.count(std::make_pair(e.idI, e.idJ))) out.push_back(e);
  }
  for (const auto& [key, s] : pending_) out.push_back(Entry{key.first, key.second, s});
  std::sort(out.begin(), out.end(), [](const Entry& x, const Entry& y) {
    return x.idI != y.idI ? x.idI < y.idI : x.idJ < y.idJ;
  });
  return out;
}

void ContactHistory::insert(const Entry& e) {
  if (e.idI == e.idJ) throw InputError("contact history: an entry needs two distinct grain ids");
  ContactState s = e.state;
  if (e.idI > e.idJ) s.spring = -s.spring;
  pending_[std::make_pair(std::min(e.idI, e.idJ), std::max(e.idI, e.idJ))] = s;
}

void ContactHistory::clear() {
  state_.clear();
  active_.clear();
  keyI_.clear();
  keyJ_.clear();
  pending_.clear();
  bound_ = false;
  dropped_ = 0;
}

}  // namespace granlc::dem

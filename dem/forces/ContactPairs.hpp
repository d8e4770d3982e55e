#pragma once
// What every pair visitor of the force loop (dem/forces/ForceLoop.hpp) holds: the contact
// law it applies and the contact history (springs, warm starts) of the listed pairs.
#include "dem/contact/ContactHistory.hpp"
#include "dem/contact/ContactLaws.hpp"

namespace granlc::dem {

class ContactPairs {
 public:
  explicit ContactPairs(const HertzMindlinContact::Params& params) : law_(params) {}

  const HertzMindlinContact& law() const { return law_; }
  ContactHistory& history() { return history_; }
  const ContactHistory& history() const { return history_; }

 protected:
  HertzMindlinContact law_;
  ContactHistory history_;
};

}  // namespace granlc::dem

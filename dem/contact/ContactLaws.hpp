#pragma once
// The registered contact laws: each is one composition of a normal, a damping, a
// tangential and a rolling part (dem/contact/ContactModel.hpp). A new law is its new
// part(s), one file each, and one line here.
#include "dem/contact/ContactModel.hpp"
#include "dem/contact/HertzNormal.hpp"
#include "dem/contact/MindlinTangential.hpp"
#include "dem/contact/NoRollingResistance.hpp"
#include "dem/contact/NormalDamping.hpp"

namespace granlc::dem {

// Hertz elastic normal force, Tsuji-form damping calibrated to the restitution, Mindlin
// tangential spring with the Coulomb limit, no rolling resistance (docs/model.md §3): the
// law of LIGGGHTS's hertz/tangential_history and of LAMMPS's pair granular hertz/material.
using HertzMindlinContact = ContactModel<HertzNormal, NormalDamping, MindlinTangential, NoRollingResistance>;

}  // namespace granlc::dem

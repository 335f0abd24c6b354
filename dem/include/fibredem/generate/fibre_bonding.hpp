// Fibre–fibre bonds created from contacts (thesis §4.2: "bonded fibre–fibre networks can be
// created at any point in the sequence by defining fibre–fibre bonds according to certain
// criteria (percentage of contacts, contacts with a minimum contact force, etc.)").
#pragma once
#include "fibredem/integrate/system.hpp"

namespace fibredem {

struct BondingCriterion {
  enum class Kind { AllContacts, RandomFraction, MinimumForce, WithinGap };
  Kind kind = Kind::AllContacts;
  double fraction = 1.0;  // RandomFraction: share of the candidate contacts bonded
  double min_force = 0;   // MinimumForce: elastic normal contact force ≥ this [N]
  double gap = 0;         // WithinGap: surface gap ≤ this (touching pairs have gap < 0) [m]
  uint64_t seed = 1;
};

// Stiffness and strength of the bonds: a beam of radius `radius` (the bonded area π r_b²) and of
// the bead-centre distance, with the bond material's E and G; or absolute values when given.
// `strength_scale` multiplies all four strengths (the thesis varies them by one factor).
struct FibreBondSpec {
  double youngs_modulus = 0, shear_modulus = 0, shear_coefficient = 0.9;
  double radius = 0;                      // bond radius r_b [m]; 0: the smaller bead radius
  double kn = 0, ks = 0, kb = 0, kt = 0;  // absolute stiffness; used when kn > 0
  double Fr0 = kInfinity, Fs0 = kInfinity, Gb0 = kInfinity, Gt0 = kInfinity;
  double strength_scale = 1.0;
  double damping = 0;
  // A new bond takes over its pair's elastic contact force (Scene::add_bond's `carried`), so the
  // forces on the beads are the same just before and after bonding and a network bonded under
  // load feels no shock; a contact whose force the bond could not carry is not bonded. false: the
  // bond starts unloaded and the contact's force vanishes.
  bool handover = true;
};

struct BondingResult {
  size_t candidates = 0;  // fibre–fibre pairs that met the geometric condition
  size_t created = 0;
  // With the handover: contacts left unbonded because the bond would fail under the force it
  // took over (the friction beyond its shear strength, say), and the sum of the forces the new
  // bonds took over, |F| [N].
  size_t overloaded = 0;
  double carried = 0;
};

// Bonds pairs of beads of different fibres in the current state. Candidates are visited in order
// of their bead global ids, so the result is independent of bead order. The system is set up again.
BondingResult create_fibre_bonds(System& s, const BondingCriterion& criterion,
                                 const FibreBondSpec& spec);

// Elastic normal force and energy of a contact of overlap δ under the scene's law, and its
// tangential stiffness k_t.
struct ContactElastic {
  double force = 0, energy = 0, tangential_stiffness = 0;
};
ContactElastic contact_elastic(const System& s, int i, int j, double delta);
// The elastic force of listed pair n on its bead i: k_n δ e_n along e_n from j to i, and −k_t ξ
// of its tangential spring ξ (the pair's history; none without friction). Zero apart.
Vec3 contact_elastic_force(const System& s, size_t n);

}  // namespace fibredem

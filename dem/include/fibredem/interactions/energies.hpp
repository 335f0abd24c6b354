// Energy of the scene by mode (thesis Figure 6): strain energy of the bonds split into normal,
// shear, bending and twist, contact energy, and kinetic energy.
#pragma once

namespace fibredem {

struct Energies {
  double kinetic = 0, rotational = 0;
  double bond_normal = 0, bond_shear = 0, bond_bending = 0, bond_twist = 0;
  double contact_normal = 0, contact_tangential = 0;
  double wall = 0;       // elastic energy of bead–wall contacts
  double potential = 0;  // gravity, relative to z = 0

  double bond() const { return bond_normal + bond_shear + bond_bending + bond_twist; }
  double strain() const { return bond() + contact_normal + contact_tangential + wall; }
  double total() const { return kinetic + rotational + strain() + potential; }
};

}  // namespace fibredem

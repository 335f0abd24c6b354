// The state of a DEM scene: beads, bonds and their types, materials, plane and mesh walls (with
// their contact history), the domain, body force, the broken-bond log, time and the counters a checkpoint
// saves. The engine that advances it (System) holds the settings, the neighbour list and the force
// kernels; a Scene has no behaviour beyond keeping its own fields consistent.
#pragma once
#include "fibredem/state/adhesion.hpp"
#include "fibredem/state/beads.hpp"
#include "fibredem/state/bonds.hpp"
#include "fibredem/state/domain.hpp"
#include "fibredem/state/material.hpp"
#include "fibredem/state/mesh_wall.hpp"
#include "fibredem/state/wall.hpp"

namespace fibredem {

struct Scene {
  Domain domain;
  Beads beads;
  Bonds bonds;
  std::vector<BondType> bond_types;
  std::vector<Material> materials;
  std::vector<PlaneWall> walls;
  std::vector<MeshWall> meshes;
  std::vector<AdhesiveType> adhesive_types;
  AdhesiveBonds adhesives;  // beads glued to plane walls
  Vec3 gravity = Vec3::Zero();
  std::vector<BrokenBond> broken_bonds;
  // Failed adhesive bonds: gid_i the bead, gid_j = −1 − the wall's index, midpoint the bond's
  // place on the wall, ratio = (1 − B, B, 0, 0) with B the mode II share at failure.
  std::vector<BrokenBond> broken_adhesives;

  double time = 0;
  int64_t step = 0;

  // Counters and sets derived from the history of the scene; a checkpoint saves them.
  struct Bookkeeping {
    double max_drift2 = 0;  // largest squared displacement since the last list build
    int64_t last_sort_step = 0;
    int32_t next_chain = 0, next_fibre = 0;
    int64_t next_bond_gid = 0, next_bead_gid = 0;
    std::vector<std::pair<int64_t, int64_t>> bonded_pairs;  // inter-fibre bonded gids, sorted
  } book;

  // Adds a fibre through the given bead centres (spacing must be ≤ 2a); returns the fibre id.
  // Bead mass and inertia carry the cylinder's mass per length ρπa² (mass_correction), else spheres.
  int add_fibre(const std::vector<Vec3>& centres, double radius, int material,
                bool mass_correction = true);
  // Adds a bond of the given type between two existing beads in their current configuration; with
  // `carried` it starts out pulling bead i with that force (Bonds::preload), e.g. the force of the
  // contact it replaces.
  void add_bond(int i, int j, int type, const Vec3& carried = Vec3::Zero());
  // Removes bond n (keeps the gid order); a cut fibre becomes two chains, an unbonded pair may
  // touch again (from the next neighbour-list build).
  void remove_bond(size_t n);
  // Every bond's reference state (length, bond vector, relative orientation) becomes its present
  // one, so the present shape of the fibres is stress-free.
  void set_bond_references();
  // Removes plane wall k and the adhesive bonds to it; the others keep their walls.
  void remove_wall(size_t k);
  // Removes every plane and mesh wall and every adhesive bond (a sheet taken off its walls).
  void remove_walls();
  int add_material(const Material& m);
  int add_bond_type(const BondType& t);

  // Mass scaling for quasi-static stages: every mass and inertia × factor (the critical step
  // grows by sqrt(factor)); factor 1/previous undoes it.
  void scale_mass(double factor);
  double mass_total() const;

  // δ = a_i + a_j − |x_j − x_i| (minimum image): how far beads i and j overlap (< 0: their gap).
  double overlap(int i, int j) const {
    return beads.radius[i] + beads.radius[j] - domain.minimum_image(beads.x[j] - beads.x[i]).norm();
  }
  // δ over the pair's contact radius 2 a_i a_j / (a_i + a_j) (a for equal beads).
  double relative_overlap(int i, int j) const {
    return overlap(i, j) * (beads.radius[i] + beads.radius[j]) /
           (2 * beads.radius[i] * beads.radius[j]);
  }
  // The largest relative overlap of a contact: beyond it the beads tunnel through each other, an
  // instability (System::check_stability) and an error in a case file.
  static constexpr double kMaxOverlap = 0.5;
};

}  // namespace fibredem

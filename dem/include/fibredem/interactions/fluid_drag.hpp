// The fluid forces on beads that every flow shares (embedded or CFD): the anisotropic slender-
// segment drag of each fibre bond, half to each end bead, a sphere law for loose beads, and
// buoyancy (docs/coupling.md, "Drag laws"). Indexed by fibre id and bead gid, so it holds
// through spatial sorting and broken bonds.
#pragma once
#include "fibredem/state/scene.hpp"
#include "fibrecfd/segment_drag.hpp"
#include "fibrecfd/sphere_drag.hpp"

namespace fibredem {

class FluidDrag {
 public:
  // Fibres: slender segments, or per-bead spheres (Schiller–Naumann), or no drag; loose beads
  // always take the sphere law unless None. As a case names them: fibre_drag_laws().
  enum class Law { Segment, Sphere, None };
  // Fibre aspect ratios p = L / (2a) come from the fibres' contour lengths in `s` as it is now.
  // Sphere-law beads take `sphere_law`; the dense-suspension laws (Di Felice, Koch–Hill) are
  // divided by the local void fraction ε, the whole fluid force of Zhou et al. (2010) set I that
  // fibreFoam's momentum equation (F1) balances.
  // `rotation` adds each bead's rotational Stokes drag (R1), which gives a rigid fibre its
  // finite Jeffery period. `mat` adds the dense-mat branch (G9) to the segment law, at the solid
  // fraction of the other fibres that the flow hands over with each site (Local::mat).
  FluidDrag(const Scene& s, Law law, double density, double viscosity, bool buoyancy,
            fibrecfd::SphereDragLaw sphere_law = fibrecfd::SphereDragLaw::SchillerNaumann,
            bool rotation = false, bool mat = false);

  // Where a drag force acts: a fibre bond (key = its gid) at its midpoint, or a bead that takes
  // a sphere law (key = −1 − its gid) at its centre.
  struct Site {
    int64_t key;
    Vec3 point;
  };
  // Calls f(site, bond index or −1, bead index or −1) for every drag site of `s` as it is now.
  template <class F>
  void for_each_site(const Scene& s, F&& f) const;
  // The fluid at a site: interstitial velocity, void fraction (sphere sites) and the mat's
  // branch of the segment law (segment sites; mat_resistance()).
  struct Local {
    Vec3 u;
    double eps = 1;
    fibrecfd::SlenderResistance mat{};
  };
  // The branch (G9) at the solid fraction φ_o of the other fibres; zero unless `mat`.
  fibrecfd::SlenderResistance mat_resistance(double phi) const {
    return mat_ ? fibrecfd::mat_resistance(viscosity_, phi) : fibrecfd::SlenderResistance{};
  }
  // Whether segment sites take the mat's branch (mat_solid_fraction gives their φ_o).
  bool mat() const { return mat_ && law_ == Law::Segment; }
  // Adds buoyancy −ρ_f V g and the drag in the fluid fluid(site) (a Local) to the forces, and
  // reports each drag force with its secant coefficient β [kg/s] (segments: a third of the
  // resistance's trace) to record(site, force, β, share), share the part of the force on the
  // beads of index below `owned` (on MPI ranks this rank's; HookStep).
  template <class Fluid, class Record>
  void apply(Scene& s, size_t owned, Fluid&& fluid, Record&& record) const;

  // (R1) T = 8πμa³(Ω − ω) on every bead, Ω = spin(bead index) half the fluid's vorticity there;
  // the fluid receives no torque (as in CFDEMcoupling). Nothing unless `rotation`.
  template <class Spin>
  void apply_rotation(Scene& s, Spin&& spin) const;
  bool rotation() const { return rotation_; }
  // Whether a site's void fraction enters the drag (a dense-suspension sphere law).
  bool uses_void_fraction() const { return dense_; }

  double density() const { return density_; }
  double viscosity() const { return viscosity_; }
  // Shortest drag relaxation time m / β of a bead at rest (segment: its half of a bond) [s].
  double relaxation_time(const Scene& s) const;

 private:
  Law law_;
  double density_, viscosity_;
  bool buoyancy_;
  fibrecfd::SphereDragLaw sphere_law_;
  bool dense_;  // a dense-suspension sphere law
  bool rotation_;
  bool mat_;
  std::vector<fibrecfd::SegmentLaw> laws_;  // per fibre id
};

// The fibre drag laws as the deposit stage's key `drag` names them (the first is its default).
inline const std::vector<Option<FluidDrag::Law>>& fibre_drag_laws() {
  static const std::vector<Option<FluidDrag::Law>> all = {
      {"segment", "anisotropic slender segments", FluidDrag::Law::Segment},
      {"stokes", "per-bead Stokes/Schiller–Naumann", FluidDrag::Law::Sphere},
      {"none", "", FluidDrag::Law::None}};
  return all;
}

template <class F>
void FluidDrag::for_each_site(const Scene& s, F&& f) const {
  if (law_ == Law::None) return;
  const Beads& b = s.beads;
  const Bonds& bd = s.bonds;
  std::vector<char> in_fibre(b.size(), 0);
  for (size_t k = 0; k < bd.size(); ++k) {
    if (!s.bond_types[bd.type[k]].fibre_bond) continue;
    const int i = bd.i[k], j = bd.j[k];
    in_fibre[i] = in_fibre[j] = 1;
    if (law_ == Law::Segment)
      f(Site{bd.gid[k], b.x[i] + 0.5 * s.domain.minimum_image(b.x[j] - b.x[i])}, int(k), -1);
  }
  for (size_t i = 0; i < b.size(); ++i)
    if (law_ == Law::Sphere || !in_fibre[i]) f(Site{-1 - b.gid[i], b.x[i]}, -1, int(i));
}

template <class Fluid, class Record>
void FluidDrag::apply(Scene& s, size_t owned, Fluid&& fluid, Record&& record) const {
  Beads& b = s.beads;
  if (buoyancy_ && density_ > 0)
    for (size_t i = 0; i < b.size(); ++i)
      b.f[i] -= density_ * (b.mass[i] / s.materials[b.material[i]].density) * s.gravity;
  // The segments in batches (fibrecfd::SegmentBatch), half of each force to each end bead (G7).
  fibrecfd::SegmentBatch batch;
  Site sites[fibrecfd::SegmentBatch::kSize];
  int bonds[fibrecfd::SegmentBatch::kSize];
  const auto flush = [&] {
    fibrecfd::segment_drag(batch, density_, viscosity_);
    for (int m = 0; m < batch.size; ++m) {
      const Vec3 F(batch.force[0][m], batch.force[1][m], batch.force[2][m]);
      const size_t i = s.bonds.i[bonds[m]], j = s.bonds.j[bonds[m]];
      b.f[i] += 0.5 * F;
      b.f[j] += 0.5 * F;
      record(sites[m], F, batch.mean_resistance[m], 0.5 * ((i < owned) + (j < owned)));
    }
    batch.size = 0;
  };
  for_each_site(s, [&](const Site& site, int k, int i) {
    if (k >= 0) {
      const int bi = s.bonds.i[k], bj = s.bonds.j[k];
      const Vec3 r = s.domain.minimum_image(b.x[bj] - b.x[bi]);
      sites[batch.size] = site;
      bonds[batch.size] = k;
      const Local at = fluid(site);
      batch.push(r, b.radius[bi], laws_[b.fibre[bi]], at.u - 0.5 * (b.v[bi] + b.v[bj]), at.mat);
      if (batch.size == fibrecfd::SegmentBatch::kSize) flush();
    } else {
      if (batch.size > 0) flush();  // the sites are recorded in their order
      const Local at = fluid(site);
      const auto d = fibrecfd::sphere_drag(sphere_law_, b.radius[i], at.u - b.v[i], density_,
                                           viscosity_, at.eps);
      const double whole = dense_ ? 1 / at.eps : 1;  // set I
      b.f[i] += whole * d.force;
      record(site, whole * d.force, whole * d.beta, static_cast<size_t>(i) < owned ? 1.0 : 0.0);
    }
  });
  flush();
}

template <class Spin>
void FluidDrag::apply_rotation(Scene& s, Spin&& spin) const {
  if (!rotation_) return;
  Beads& b = s.beads;
  for (size_t i = 0; i < b.size(); ++i) {
    const double a = b.radius[i];
    b.t[i] += 8 * M_PI * viscosity_ * a * a * a * (spin(i) - b.w[i]);
  }
}

}  // namespace fibredem

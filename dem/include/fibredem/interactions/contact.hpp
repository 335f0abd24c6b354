// Bead–bead and bead–wall contact laws, and their registration: a normal law (linear spring
// k_n = πE_t a/2, ESyS-Particle form; Hertz, LIGGGHTS `hertz`; none) and a tangential law (spring
// and dashpot with history and a Coulomb limit on their sum, Luding 2008, LAMMPS `pair
// granular`, or on the spring alone, LIGGGHTS `tangential history`), damping from a coefficient
// of restitution (docs/model.md §4).
//
// Each law is a policy struct below, and NormalLaws / TangentialLaws at the end of this file are
// the one list of each family: the case key contact.model or contact.tangential (and
// docs/parameters.md) lists their names and meanings, the force kernels are instantiated for
// every pair of them (ForceKernels::choose), the time-step estimate and fibre bonding ask the
// policy, and a checkpoint stores its id. Adding a law is this file (docs/extending.md).
#pragma once
#include "fibredem/state/material.hpp"
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace fibredem {

// The laws' ids, as checkpoints store them: append new ones, never renumber.
enum class NormalLaw { None, Linear, Hertz };
enum class TangentialLaw { Luding, Liggghts };

struct ContactSettings {
  NormalLaw normal = NormalLaw::Hertz;
  bool friction = true;  // tangential spring with Coulomb limit
  TangentialLaw tangential = TangentialLaw::Luding;
  int exclusion_bonds = 2;  // beads of one chain within this many bonds never touch
  double skin = -1;         // Verlet skin [m]; <0: kSkinPerRadius × smallest bead radius
  // The default skin in bead radii: the list is rebuilt once a bead moved half of it, 0.15 a
  // (LAMMPS' default skin is 0.3 σ in reduced units).
  static constexpr double kSkinPerRadius = 0.3;
};

// Parameters of one pair of materials, precomputed at set-up.
struct ContactPair {
  double Yeff = 0, Geff = 0;  // Hertz: 1/Y* = Σ(1−ν²)/E_t, 1/G* = Σ 2(2−ν)(1+ν)/E_t
  double beta = 0;            // ln e / sqrt(ln² e + π²)
  double Et_eff = 0;          // linear: harmonic mean of the transverse moduli
  double kt_over_kn = 0;      // linear: Mindlin ratio 2(1−ν)/(2−ν)
  double mu = 0;              // Coulomb coefficient (mean of the two)
  // Damping coefficients: γ = c · d with d = sqrt(sqrt(R* δ) m*) (Hertz) or sqrt(R* m*) (linear).
  double hertz_cn = 0, hertz_ct = 0, linear_cn = 0, linear_ct = 0;
  static ContactPair of(const Material& a, const Material& b);
};

namespace detail {

// Normal laws. Each has its id, its name and meaning in the case file; `contacts` (false: no
// contact search at all); for the kernels k_n and k_t at overlap δ and d with γ_n = c_n d,
// γ_t = c_t d, and the elastic energy factor (energy = factor k_n δ²); for the time-step estimate
// the ω² it adds to a bead's stiffest bond mode and a step bound of its own.

struct HertzNormal {
  static constexpr NormalLaw id = NormalLaw::Hertz;
  static constexpr const char* name = "hertz";
  static constexpr const char* meaning = "as LIGGGHTS";
  static constexpr bool contacts = true;
  // k_n = 4/3 Y* sqrt(R* δ), k_t = 8 G* sqrt(R* δ) (LIGGGHTS normal_model_hertz).
  static void stiffness(const ContactPair& p, double reff, double delta, double meff, double& kn,
                        double& kt, double& d) {
    const double s = std::sqrt(reff * delta);
    kn = 4.0 / 3.0 * p.Yeff * s;
    kt = 8.0 * p.Geff * s;
    d = std::sqrt(s * meff);
  }
  static double cn(const ContactPair& p) { return p.hertz_cn; }
  static double ct(const ContactPair& p) { return p.hertz_ct; }
  static constexpr double energy_factor = 0.4;
  // The stiffness grows with the overlap: no fixed ω², the Rayleigh time instead.
  static double bead_omega2(const Material&, double, double) { return 0; }
  static constexpr const char* time_limit = "Hertz contact (Rayleigh time)";
  // The Rayleigh time T_R = π a sqrt(ρ/G) / (0.1631 ν + 0.8766) (docs/model.md, time step).
  static double bead_time_limit(const Material& m, double mass, double radius) {
    const double rho = mass / (4.0 / 3.0 * kPi * std::pow(radius, 3));
    const double G = m.transverse_modulus / (2 * (1 + m.poisson_ratio));
    return kPi * radius * std::sqrt(rho / G) / (0.1631 * m.poisson_ratio + 0.8766);
  }
};

struct LinearNormal {
  static constexpr NormalLaw id = NormalLaw::Linear;
  static constexpr const char* name = "linear";
  static constexpr const char* meaning = "k_n = πE_t a/2, as ESyS";
  static constexpr bool contacts = true;
  // k_n = π E_t a*/2 with a* = 2 R*, k_t = k_n 2(1−ν)/(2−ν) (ESyS-Particle, thesis §4.1).
  static void stiffness(const ContactPair& p, double reff, double, double meff, double& kn,
                        double& kt, double& d) {
    kn = kPi * p.Et_eff * reff;
    kt = kn * p.kt_over_kn;
    d = std::sqrt(reff * meff);
  }
  static double cn(const ContactPair& p) { return p.linear_cn; }
  static double ct(const ContactPair& p) { return p.linear_ct; }
  static constexpr double energy_factor = 0.5;
  // Two contacts (an equal bead or a wall on each side), Gershgorin: ω² ≤ 4 k_n / m.
  static double bead_omega2(const Material& m, double radius, double inv_mass) {
    const ContactPair p = ContactPair::of(m, m);
    return 2 * kPi * p.Et_eff * radius * inv_mass;
  }
  static constexpr const char* time_limit = "";
  static double bead_time_limit(const Material&, double, double) {
    return std::numeric_limits<double>::infinity();
  }
};

struct NoContact {
  static constexpr NormalLaw id = NormalLaw::None;
  static constexpr const char* name = "none";
  static constexpr const char* meaning = "no contact search";
  static constexpr bool contacts = false;
  static double bead_omega2(const Material&, double, double) { return 0; }
  static constexpr const char* time_limit = "";
  static double bead_time_limit(const Material&, double, double) {
    return std::numeric_limits<double>::infinity();
  }
};

// Vectors as plain arrays: the compiler vectorizes a loop over contacts of these, not of Eigen's
// 3-vectors (whose operations are partly SSE intrinsics).
using V3 = double[3];
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Tangential laws. Each has its id, name and meaning, the tag it adds to the kernel description,
// and takes the history s (advanced by v_t dt and projected onto the tangent plane), k_t, the
// dashpot γ_t, v_t and the damped normal force F_n (> 0 compressive), sets the tangential force
// Ft on bead i and leaves in s the history for the next step. Without branches.

// contact.friction = false (or μ = 0 everywhere): no tangential force; not a choice of the case.
struct NoFriction {
  static constexpr bool friction = false;
};

// Luding (2008), LAMMPS pair granular: the trial force −k_t ξ − γ_t v_t is capped at μ max(F_n, 0).
// When capped, the spring takes the capped force, ξ = −F_t/k_t (LAMMPS takes
// ξ = −(F_t + γ_t v_t)/k_t, which stores the dashpot in ξ: with k_t ∝ sqrt(δ) and γ_t ∝ δ^¼ that
// stored part outgrows the dashpot while δ grows, and turns the friction along the slip early in
// an impact; docs/model.md §4). Under tension (F_n ≤ 0) the force is zero and so is ξ: an unloaded
// contact stores no tangential deformation, and reloads from zero.
struct LudingTangential {
  static constexpr TangentialLaw id = TangentialLaw::Luding;
  static constexpr const char* name = "luding";
  static constexpr const char* meaning =
      "spring + dashpot capped at μ F_n, none under tension, as LAMMPS granular";
  static constexpr const char* tag = "friction";
  static constexpr bool friction = true;
  static void force(double mu, double Fn, double kt, double damping, const V3& vtr, V3& s, V3& Ft) {
    const double loaded = Fn > 0 ? 1.0 : 0.0;
    const double cap = mu * Fn * loaded;
    V3 trial;
    for (int c = 0; c < 3; ++c) trial[c] = -kt * s[c] - damping * vtr[c];
    const double trial2 = dot(trial, trial);
    const bool sliding = trial2 > cap * cap;
    const double scale = sliding ? cap / std::sqrt(trial2) : 1.0;
    const double inv_kt = kt > 0 ? 1 / kt : 0.0;  // k_t = 0 only at δ = 0 (Hertz)
    for (int c = 0; c < 3; ++c) {
      Ft[c] = scale * trial[c];
      s[c] = loaded * (sliding ? -Ft[c] * inv_kt : s[c]);
    }
  }
};

// LIGGGHTS 3.8 tangential_model_history: the spring alone is cut back to k_t|ξ| = μ|F_n|, and the
// dashpot acts only while it sticks.
struct LiggghtsTangential {
  static constexpr TangentialLaw id = TangentialLaw::Liggghts;
  static constexpr const char* name = "liggghts";
  static constexpr const char* meaning =
      "spring alone capped at μ|F_n|, dashpot only while sticking, as LIGGGHTS 3.8";
  static constexpr const char* tag = "friction(liggghts)";
  static constexpr bool friction = true;
  static void force(double mu, double Fn, double kt, double damping, const V3& vtr, V3& s, V3& Ft) {
    const double Ft_friction = mu * std::fabs(Fn);
    const double shear2 = kt * kt * dot(s, s);
    const bool sliding = shear2 > Ft_friction * Ft_friction;
    const double cut = sliding ? Ft_friction / std::sqrt(shear2) : 1.0;
    const double dashpot = sliding ? 0.0 : damping;
    for (int c = 0; c < 3; ++c) {
      s[c] *= cut;
      Ft[c] = -kt * s[c] - dashpot * vtr[c];
    }
  }
};

template <class... Law>
struct LawList {};

// Calls f(Law{}) for the law of `list` whose id is `id` (a logic error if none is: ids come from
// the case file's choices or a checked checkpoint).
template <class... Law, class Id, class F>
void visit_law(LawList<Law...>, Id id, F&& f) {
  const bool found = ((Law::id == id ? (f(Law{}), true) : false) || ...);
  if (!found) throw std::logic_error("a contact law id that no law is registered under");
}

template <class... Law, class Id>
bool registered(LawList<Law...>, Id id) {
  return ((Law::id == id) || ...);
}

}  // namespace detail

// The registered laws, in the order the case file's choices list them (the first is the default).
using NormalLaws = detail::LawList<detail::HertzNormal, detail::LinearNormal, detail::NoContact>;
using TangentialLaws = detail::LawList<detail::LudingTangential, detail::LiggghtsTangential>;

// The registered laws as a case file chooses them (their ids as the values).
template <class Id, class... Law>
const std::vector<Option<Id>>& law_options(detail::LawList<Law...>) {
  static const std::vector<Option<Id>> all = {{Law::name, Law::meaning, Law::id}...};
  return all;
}
inline const std::vector<Option<NormalLaw>>& normal_laws() {
  return law_options<NormalLaw>(NormalLaws{});
}
inline const std::vector<Option<TangentialLaw>>& tangential_laws() {
  return law_options<TangentialLaw>(TangentialLaws{});
}

}  // namespace fibredem

// The bond stage (thesis §4.2): fibre–fibre bonds created at the contacts of the current network
// by a criterion, with their own stiffness (a beam of the bonded radius) and strength, and one
// scale factor on all four strengths (thesis §6 varies bond strength this way).
#include "fibredem/generate/fibre_bonding.hpp"
#include "fibredem/stages/stage.hpp"
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The Poisson's ratio that gives a bond's default shear modulus G_b = E_b / (2 (1 + ν)): 0.3, the
// materials' default (fibredem/state/material.hpp), for a bond of the fibres' own cellulose.
constexpr double kBondPoissonRatio = 0.3;

// Which contacts bond (fibredem/generate/fibre_bonding.hpp).
const std::vector<Option<BondingCriterion::Kind>>& criteria() {
  using K = BondingCriterion::Kind;
  static const std::vector<Option<K>> all = {{"all", "all touching pairs", K::AllContacts},
                                             {"fraction", "a random fraction", K::RandomFraction},
                                             {"force", "those above min_force", K::MinimumForce},
                                             {"gap", "those within gap", K::WithinGap}};
  return all;
}

class Bond final : public Stage {
 public:
  explicit Bond(Section& k) {
    c_.kind = k.choice("criterion", criteria()).value;
    c_.fraction = k.quantity("fraction");
    c_.min_force = k.quantity("min_force");
    c_.gap = k.quantity("gap");
    c_.seed = static_cast<uint64_t>(k.integer("seed"));
    spec_.youngs_modulus = k.quantity("youngs_modulus");
    spec_.shear_modulus =
        k.quantity("shear_modulus", spec_.youngs_modulus / (2 * (1 + kBondPoissonRatio)));
    spec_.radius = k.quantity("radius");
    spec_.Fr0 = k.quantity("normal_strength");
    spec_.Fs0 = k.quantity("shear_strength");
    spec_.Gb0 = k.quantity("bending_strength");
    spec_.Gt0 = k.quantity("twist_strength");
    spec_.strength_scale = k.quantity("strength_scale");
    spec_.damping = k.quantity("damping");
    spec_.handover = k.boolean("handover");
  }

  void run(StageRun& run) override {
    System& s = run.system();
    const BondingResult r = create_fibre_bonds(s, c_, spec_);
    summary_ =
        fmt::format("{} fibre–fibre bonds from {} candidate contacts", r.created, r.candidates);
    if (spec_.handover)
      summary_ += fmt::format(
          ", taking over {:.4g} N of contact force ({} not bonded: their force "
          "would break the bond)",
          r.carried, r.overloaded);
    run.log(summary_);
    run.advance(run.planned_steps());  // let the bonded network settle
    run.output().write_structure(s);
  }

  std::string figure(System& s) const override {
    return fmt::format("{}, kinetic {:.4g} J", summary_, s.energies().kinetic);
  }

 private:
  BondingCriterion c_;
  FibreBondSpec spec_;
  std::string summary_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Bond>(keys); }

}  // namespace

StageType bond_stage() {
  return {
      "bond",
      "Fibre–fibre bonds at contacts of the network by a criterion, then the bonded network "
      "settles for the stage's duration.",
      {"fibres"},
      {"bonded network"},
      {choice_key("criterion", criteria(), "which contacts bond"),
       {"fraction", T::Quantity, dim::none, "1", "criterion = fraction: share bonded", B::Fraction},
       {"min_force", T::Quantity, dim::force, "0", "criterion = force: least elastic contact force",
        B::NonNegative},
       {"gap", T::Quantity, dim::length, "0", "criterion = gap: largest surface gap",
        B::NonNegative},
       {"seed", T::Integer, dim::none, "1", "random seed (criterion = fraction)"},
       {"youngs_modulus", T::Quantity, dim::pressure, kRequired, "bond modulus E_b", B::Positive},
       {"shear_modulus", T::Quantity, dim::pressure,
        fmt::format("= youngs_modulus / (2 (1 + {}))", kBondPoissonRatio),
        fmt::format("bond shear modulus G_b (isotropic, ν = {})", kBondPoissonRatio), B::Positive},
       {"radius", T::Quantity, dim::length, "0",
        "bonded radius r_b (area π r_b²); 0: the bead radius", B::NonNegative},
       {"normal_strength", T::Quantity, dim::force, "inf", "F_r0", B::Positive},
       {"shear_strength", T::Quantity, dim::force, "inf", "F_s0", B::Positive},
       {"bending_strength", T::Quantity, dim::moment, "inf", "Γ_b0", B::Positive},
       {"twist_strength", T::Quantity, dim::moment, "inf", "Γ_t0", B::Positive},
       {"strength_scale", T::Quantity, dim::none, "1", "factor on all four strengths", B::Positive},
       {"damping", T::Quantity, dim::none, "0", "damping ratio ζ of the bonds", B::NonNegative},
       {"handover", T::Boolean, dim::none, "true",
        "a new bond takes over its contact's elastic force (normal and friction spring), so "
        "bonding under load is no shock; false: it starts unloaded"}},
      make};
}

}  // namespace fibredem
